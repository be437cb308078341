/* version.h - the build's version (the Makefile passes `git describe` as MOTORNET_VERSION),
 * for --version and the campaigns' created_by (one default for both). */
#ifndef MOTORNET_VERSION_H
#define MOTORNET_VERSION_H

#ifndef MOTORNET_VERSION
#define MOTORNET_VERSION "0.1.0-dev"
#endif

#endif

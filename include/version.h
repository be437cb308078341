/* version.h - the build's version (the Makefile passes `git describe` as MOTORNET_VERSION),
 * for --version, the campaigns' created_by and the store's not-retried marks. */
#ifndef MOTORNET_VERSION_H
#define MOTORNET_VERSION_H

#ifndef MOTORNET_VERSION
#define MOTORNET_VERSION "0.1.0-dev"
#endif

#endif

# a fallback that is neither newton nor none
W: 16
relax: {method: trust, fallback: newtn}

/* Preprocessor diagnostics point into the file that caused them. */
#include "missing.h"
#define F(a, b) a + b
#if 1 / 0
#endif
surface pp() { Ci = F(1); }
#if 1

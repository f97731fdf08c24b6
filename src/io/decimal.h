/* Strict decimal text, shared by the command line and the course names (circle:R). */
#ifndef VDS_IO_DECIMAL_H
#define VDS_IO_DECIMAL_H

/* 1 when t is exactly [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]: no blanks, no
 * hex, no inf or nan, nothing after it (strtod would take all of those); else 0. */
int decimal_syntax(const char *t);

#endif

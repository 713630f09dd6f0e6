#ifndef CM_SEMIHOST_H
#define CM_SEMIHOST_H
/* Writes a NUL-terminated string to the host's stdout. */
void sh_print(const char *s);
#endif

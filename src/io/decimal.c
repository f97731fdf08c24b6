/* Strict decimal text (decimal.h). */
#include "decimal.h"

#include <stddef.h>

int decimal_syntax(const char *t)
{
    size_t i = 0, digits = 0;
    if (t[i] == '+' || t[i] == '-')
        ++i;
    while (t[i] >= '0' && t[i] <= '9')
        ++i, ++digits;
    if (t[i] == '.') {
        ++i;
        while (t[i] >= '0' && t[i] <= '9')
            ++i, ++digits;
    }
    if (digits == 0)
        return 0;
    if (t[i] == 'e' || t[i] == 'E') {
        ++i;
        if (t[i] == '+' || t[i] == '-')
            ++i;
        size_t e = 0;
        while (t[i] >= '0' && t[i] <= '9')
            ++i, ++e;
        if (e == 0)
            return 0;
    }
    return t[i] == '\0';
}

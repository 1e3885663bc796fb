/* once_user.sl -- a #pragma once header included twice. */
#include "once.h"
#include "once.h"

surface once_user (float k = 0.5;)
{
    Ci = square (k) * Cs;
    Oi = 1;
}

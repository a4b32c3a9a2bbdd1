/* SPDX-License-Identifier: MIT */
#include "snake/status.h"

const char *snake_status_str(snake_status_t status)
{
    switch (status) {
    case SNAKE_OK: return "SNAKE_OK";
    case SNAKE_E_NULL: return "SNAKE_E_NULL";
    case SNAKE_E_NONFINITE: return "SNAKE_E_NONFINITE";
    case SNAKE_E_RANGE: return "SNAKE_E_RANGE";
    case SNAKE_E_SINGULAR: return "SNAKE_E_SINGULAR";
    case SNAKE_E_FULL: return "SNAKE_E_FULL";
    case SNAKE_E_EMPTY: return "SNAKE_E_EMPTY";
    case SNAKE_E_NOT_FOUND: return "SNAKE_E_NOT_FOUND";
    case SNAKE_E_IO: return "SNAKE_E_IO";
    }
    return "SNAKE_E_UNKNOWN";
}

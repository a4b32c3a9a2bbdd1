/* SPDX-License-Identifier: MIT
 * sim_const.h - the constants every host program needs once.
 */
#ifndef SIM_CONST_H
#define SIM_CONST_H

#define SIM_PI  3.14159265358979323846
#define SIM_DEG (SIM_PI / 180.0) /* rad per degree */

#endif /* SIM_CONST_H */

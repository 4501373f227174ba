/* GENERATED FILE, do not edit: written by lib/drl/gen_exp_table.py
 * (python3 lib/drl/gen_exp_table.py rewrites it).
 *
 * DRL_EXP_NEG[i] = round(65535 * exp(-i / 16)), i = 0 .. 255: the weight
 * of an action whose value is i/16 temperatures below the best one. Entry 0
 * is 65535, so the greedy action's weight is never 0; entries from 189 on
 * round to 0 and are kept only so that the index range is a plain power of two.
 * On the AVR the table lives in flash (PROGMEM, 512 bytes) and is read with
 * pgm_read_word; on the host it is an ordinary const array.
 */
#ifndef DRL_EXP_TABLE_H
#define DRL_EXP_TABLE_H

#include <stdint.h>
#ifdef __AVR__
#include <avr/pgmspace.h>
#define DRL_EXP_NEG_STORAGE PROGMEM
#else
#define DRL_EXP_NEG_STORAGE
#endif

#define DRL_EXP_NEG_SIZE 256
#define DRL_EXP_NEG_STEP_SHIFT 4 /* index = x * 2^4 */

static const uint16_t DRL_EXP_NEG[DRL_EXP_NEG_SIZE] DRL_EXP_NEG_STORAGE = {
  65535u, 61564u, 57834u, 54330u, 51039u, 47946u, 45042u, 42313u,
  39749u, 37341u, 35078u, 32953u, 30957u, 29081u, 27319u, 25664u,
  24109u, 22648u, 21276u, 19987u, 18776u, 17639u, 16570u, 15566u,
  14623u, 13737u, 12905u, 12123u, 11388u, 10698u, 10050u,  9441u,
   8869u,  8332u,  7827u,  7353u,  6907u,  6489u,  6096u,  5726u,
   5379u,  5054u,  4747u,  4460u,  4190u,  3936u,  3697u,  3473u,
   3263u,  3065u,  2879u,  2705u,  2541u,  2387u,  2242u,  2107u,
   1979u,  1859u,  1746u,  1641u,  1541u,  1448u,  1360u,  1278u,
   1200u,  1128u,  1059u,   995u,   935u,   878u,   825u,   775u,
    728u,   684u,   642u,   604u,   567u,   533u,   500u,   470u,
    442u,   415u,   390u,   366u,   344u,   323u,   303u,   285u,
    268u,   252u,   236u,   222u,   209u,   196u,   184u,   173u,
    162u,   153u,   143u,   135u,   127u,   119u,   112u,   105u,
     99u,    93u,    87u,    82u,    77u,    72u,    68u,    64u,
     60u,    56u,    53u,    50u,    47u,    44u,    41u,    39u,
     36u,    34u,    32u,    30u,    28u,    27u,    25u,    23u,
     22u,    21u,    19u,    18u,    17u,    16u,    15u,    14u,
     13u,    13u,    12u,    11u,    10u,    10u,     9u,     9u,
      8u,     8u,     7u,     7u,     6u,     6u,     6u,     5u,
      5u,     5u,     4u,     4u,     4u,     4u,     3u,     3u,
      3u,     3u,     3u,     2u,     2u,     2u,     2u,     2u,
      2u,     2u,     2u,     1u,     1u,     1u,     1u,     1u,
      1u,     1u,     1u,     1u,     1u,     1u,     1u,     1u,
      1u,     1u,     1u,     1u,     1u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
      0u,     0u,     0u,     0u,     0u,     0u,     0u,     0u,
};

/* i must be below DRL_EXP_NEG_SIZE. */
static inline uint16_t drl_exp_neg(uint16_t i)
{
#ifdef __AVR__
  return pgm_read_word(&DRL_EXP_NEG[i]);
#else
  return DRL_EXP_NEG[i];
#endif
}

#endif

#ifndef TINY_ERROR_H
#define TINY_ERROR_H

/* TinyOS 2 error codes (TEP 2 values); error_t combines with ecombine. */
enum {
  SUCCESS  = 0,
  FAIL     = 1,
  ESIZE    = 2,
  ECANCEL  = 3,
  EOFF     = 4,
  EBUSY    = 5,
  EINVAL   = 6,
  ERETRY   = 7,
  ERESERVE = 8,
  EALREADY = 9,
  ENOMEM   = 10,
  ENOACK   = 11,
  ETIMEOUT = 12,
  ELAST    = 12,
};

typedef uint8_t error_t @combine("ecombine");

error_t ecombine(error_t r1, error_t r2) @safe()
{
  return r1 == r2 ? r1 : FAIL;
}

#endif

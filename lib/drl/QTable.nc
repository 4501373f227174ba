/* A table of fixed-point values (FixedPoint.h) over states x actions. */
interface QTable {
  command int16_t get(uint8_t state, uint8_t action);
  command void set(uint8_t state, uint8_t action, int16_t value);
  /* The row of one state, for the exploration policies. */
  command const int16_t* row(uint8_t state);
  command int16_t max(uint8_t state);
  /* The greedy action; ties are broken by the mote's id (FixedPoint.h). */
  command uint8_t argmax(uint8_t state);
}

#include "sim_room.h"

module SimRoomP @safe() {
  provides interface Init;
  provides interface Room;
}
implementation {
  sim_event_t observedEvent;

  void observed(sim_event_t* e) {
    uint32_t iteration;
    uint8_t state, last;
    int32_t reward;
    sim_room_observation(&iteration, &state, &reward, &last);
    signal Room.observed(iteration, state, reward, last);
  }

  command error_t Init.init() {
    sim_event_init(&observedEvent, SIM_EV_ROOM, observed);
    sim_room_register(&observedEvent);
    return SUCCESS;
  }

  command error_t Room.act(uint8_t level, uint8_t greedy) {
    return sim_room_act(level, greedy) == 0 ? SUCCESS : FAIL;
  }
}

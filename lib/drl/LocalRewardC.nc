/* The mote's own local reward, as it is: no messages. */
module LocalRewardC @safe() {
  provides interface RewardSource;
}
implementation {
  int32_t reward;

  task void give() {
    signal RewardSource.collected(reward);
  }

  command error_t RewardSource.collect(uint16_t iteration, int32_t local) {
    reward = local * 256;
    post give();
    return SUCCESS;
  }
}

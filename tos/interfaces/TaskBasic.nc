/* TEP 106: what nesC's `task` and `post` compile to. */
interface TaskBasic {
  async command error_t postTask();
  event void runTask();
}

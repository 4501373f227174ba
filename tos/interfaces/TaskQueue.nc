/* The FIFO of pending task ids behind a TEP 106 scheduler: a task is in it at
 * most once, so posting a pending task fails. */
interface TaskQueue {
  async command void init();
  async command bool push(uint8_t id);
  async command uint8_t pop();
  async command bool isEmpty();
}

/* A FIFO of task ids threaded through one byte per task (TEP 106): next[id]
 * links the pending tasks, and a task is pending iff it is the tail or has a
 * successor, so a second post of a pending task is refused. Callers hold the
 * atomic section. */
module TaskQueueP @safe() {
  provides interface TaskQueue;
}
implementation {
  enum {
    NUM_TASKS = uniqueCount("TinySchedulerC.TaskBasic"),
    NO_TASK = 255,
  };

  /* norace: every caller already holds the atomic section (see above). */
  norace uint8_t head;
  norace uint8_t tail;
  norace uint8_t next[NUM_TASKS];

  async command void TaskQueue.init() {
    memset((void *)next, NO_TASK, sizeof(next));
    head = NO_TASK;
    tail = NO_TASK;
  }

  async command bool TaskQueue.isEmpty() {
    return head == NO_TASK;
  }

  async command bool TaskQueue.push(uint8_t id) {
    if (id >= NUM_TASKS || next[id] != NO_TASK || tail == id)
      return FALSE;
    if (head == NO_TASK)
      head = id;
    else
      next[tail] = id;
    tail = id;
    return TRUE;
  }

  async command uint8_t TaskQueue.pop() {
    uint8_t id = head;
    if (id != NO_TASK) {
      head = next[id];
      if (head == NO_TASK)
        tail = NO_TASK;
      next[id] = NO_TASK;
    }
    return id;
  }
}

module TestSchedulerC @safe() {
  uses interface Boot;
  uses interface Random;
}
implementation {
  enum { LOG_SIZE = 16 };

  uint8_t log[LOG_SIZE];   /* task letters in the order they ran */
  uint8_t logged;
  error_t firstPost;       /* SUCCESS expected */
  error_t repost;          /* EBUSY expected: a is still pending */
  error_t repostAfterRun;  /* SUCCESS expected: a posts itself once it runs */
  uint8_t aRuns;
  uint16_t draws[4];

  void record(uint8_t letter) {
    if (logged < LOG_SIZE)
      log[logged++] = letter;
  }

  task void d() { record('d'); }

  task void a() {
    record('a');
    if (++aRuns == 1) {
      repostAfterRun = post a();
      post d();
    }
  }

  task void b() { record('b'); }
  task void c() { record('c'); }

  event void Boot.booted() {
    uint8_t i;
    for (i = 0; i < 4; i++)
      draws[i] = call Random.rand16();
    firstPost = post a();
    post b();
    repost = post a();
    post c();
  }
}

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "sim_core.h"
#include "sim_eeprom.h"
#include "sim_energy.h"
#include "sim_plugin.h"
#include "sim_radio.h"
#include "sim_serial.h"

uint16_t sim_current_node;

typedef struct {
  uint8_t on;
  uint8_t booted;
  sim_time_t boot_time;
  uint32_t clock_offset;
  uint32_t reboots;
  sim_event_t boot_event;
} mote_t;

static mote_t *motes;
static int max_motes;

/* The event queue (see below): a heap of keyed slots, and FIFO lanes. */
typedef struct {
  sim_time_t time;
  uint64_t seq;
  sim_event_t *e;
} slot_t;

typedef struct {
  sim_time_t delay;
  sim_event_t *head, *tail;
} lane_t;

static slot_t *heap;
static size_t heap_len, heap_cap;
static lane_t lanes[] = { { 0, NULL, NULL }, { SIM_TASK_LATENCY, NULL, NULL } };
#define N_LANES (sizeof lanes / sizeof lanes[0])

static uint64_t next_seq;
static sim_time_t now;
static uint64_t events_run;
static int stop_requested;
static uint64_t trace_hash;
static FILE *trace_file;
static uint64_t rng_state;
static uint64_t run_seed;
static char last_error[512];

#define FNV_OFFSET 1469598103934665603ULL
#define FNV_PRIME 1099511628211ULL

/* ---- errors ---------------------------------------------------------- */

void sim_set_error(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(last_error, sizeof last_error, fmt, ap);
  va_end(ap);
}

const char *sim_last_error(void) { return last_error; }

static void out_of_memory(const char *what)
{
  fprintf(stderr, "tossim: out of memory for %s\n", what);
  abort();
}

void *sim_must_realloc(void *ptr, size_t size, const char *what)
{
  void *p = realloc(ptr, size);
  if (!p)
    out_of_memory(what);
  return p;
}

void *sim_must_calloc(size_t size, const char *what)
{
  void *p = calloc(1, size);
  if (!p)
    out_of_memory(what);
  return p;
}

/* ---- random stream (splitmix64) -------------------------------------- */

static uint64_t splitmix64(uint64_t *state)
{
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t sim_random64(void) { return splitmix64(&rng_state); }
uint32_t sim_random32(void) { return (uint32_t)(sim_random64() >> 32); }
double sim_random_unit(void) { return (double)(sim_random64() >> 11) * (1.0 / 9007199254740992.0); }

uint16_t sim_mote_seed16(int mote)
{
  /* Independent of the order in which motes boot: a function of seed and id. */
  uint64_t s = run_seed ^ (0xa5a5a5a5ULL * (uint64_t)(mote + 1));
  return (uint16_t)(splitmix64(&s) >> 48);
}

void sim_seed(uint64_t seed)
{
  run_seed = seed;
  rng_state = seed;
}

size_t sim_struct_size(const char *name)
{
  static const struct { const char *name; size_t size; } sizes[] = {
    { "sim_energy_report_t", sizeof(sim_energy_report_t) },
    { "sim_radio_stats_t", sizeof(sim_radio_stats_t) },
  };
  for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
    if (strcmp(sizes[i].name, name) == 0)
      return sizes[i].size;
  for (int i = 0; i < sim_plugin_count(); i++) {
    size_t n = sim_plugin(i)->struct_size ? sim_plugin(i)->struct_size(name) : 0;
    if (n)
      return n;
  }
  return 0;
}

/* ---- set-up ------------------------------------------------------------ */

int sim_init(int n)
{
  if (n <= 0 || n > sim_app_max_motes()) {
    sim_set_error("mote count %d outside 1..%d (the program was compiled for %d motes)",
                  n, sim_app_max_motes(), sim_app_max_motes());
    return -1;
  }
  free(motes);
  motes = calloc((size_t)n, sizeof *motes);
  if (!motes) {
    sim_set_error("out of memory for %d motes", n);
    return -1;
  }
  max_motes = n;
  sim_reset();
  if (sim_radio_init(n) || sim_energy_init(n) || sim_serial_init(n) || sim_eeprom_init(n))
    return -1;
  return 0;
}

void sim_reset(void)
{
  heap_len = 0;
  for (size_t i = 0; i < N_LANES; i++)
    lanes[i].head = lanes[i].tail = NULL;
  next_seq = 0;
  now = 0;
  stop_requested = 0;
  events_run = 0;
  trace_hash = FNV_OFFSET;
  for (int i = 0; i < max_motes; i++) {
    memset(&motes[i], 0, sizeof motes[i]);
  }
}

int sim_max_motes(void) { return max_motes; }
int sim_mote_valid(int mote) { return mote >= 0 && mote < max_motes; }
sim_time_t sim_time(void) { return now; }
double sim_time_seconds(void) { return (double)now / (double)SIM_TICKS_PER_SEC; }

/* ---- the event queue ---------------------------------------------------
 * Events run in (time, seq) order. Most are inserted a fixed delay from now:
 * at once (deliveries, sendDone) or a task latency ahead (every task). Since
 * now never goes back, the events of one such delay arrive in time order, so
 * each delay has a FIFO lane instead of a trip through the heap; the next
 * event is the earliest of the heap's top and the lanes' heads.
 *
 * The heap holds keyed slots and never writes to the events themselves:
 * cancelling (or re-inserting) an event only marks it, and a slot whose seq
 * no longer matches its event's is dropped when it reaches the top. Sifting
 * therefore touches one contiguous array, whatever the number of motes. */

enum { NOT_QUEUED = 0, IN_HEAP = 1, IN_LANE = 2 };   /* IN_LANE + lane index */

/* (time, seq) as one 128-bit number: time is never negative, so the order
 * is the pair's, and the compiler compares it without a branch, which the
 * sifts' data-dependent comparisons otherwise mispredict. */
static inline unsigned __int128 order_key(sim_time_t time, uint64_t seq)
{
  return (unsigned __int128)(uint64_t)time << 64 | seq;
}

static inline int earlier(const slot_t *a, const slot_t *b)
{
  return order_key(a->time, a->seq) < order_key(b->time, b->seq);
}

static void sift_up(size_t i)
{
  slot_t s = heap[i];
  while (i > 0) {
    size_t parent = (i - 1) / 2;
    if (!earlier(&s, &heap[parent]))
      break;
    heap[i] = heap[parent];
    i = parent;
  }
  heap[i] = s;
}

static void sift_down(size_t i)
{
  slot_t s = heap[i];
  for (;;) {
    size_t child = 2 * i + 1;
    if (child >= heap_len)
      break;
    if (child + 1 < heap_len && earlier(&heap[child + 1], &heap[child]))
      child++;
    if (!earlier(&heap[child], &s))
      break;
    heap[i] = heap[child];
    i = child;
  }
  heap[i] = s;
}

static void heap_pop(void)
{
  heap_len--;
  if (heap_len > 0) {
    heap[0] = heap[heap_len];
    sift_down(0);
  }
}

static int slot_live(const slot_t *s)
{
  return s->e->queued_in == IN_HEAP && s->e->seq == s->seq;
}

/* Drops cancelled slots from the top, so heap[0] (if any) is a live event. */
static void heap_clean_top(void)
{
  while (heap_len > 0 && !slot_live(&heap[0]))
    heap_pop();
}

static void lane_remove(lane_t *l, sim_event_t *e)
{
  if (e->prev)
    e->prev->next = e->next;
  else
    l->head = e->next;
  if (e->next)
    e->next->prev = e->prev;
  else
    l->tail = e->prev;
  e->prev = e->next = NULL;
}

static void lane_append(lane_t *l, sim_event_t *e)
{
  e->next = NULL;
  e->prev = l->tail;
  if (l->tail)
    l->tail->next = e;
  else
    l->head = e;
  l->tail = e;
}

void sim_event_init(sim_event_t *e, uint8_t kind, void (*handle)(sim_event_t *))
{
  sim_queue_cancel(e);
  memset(e, 0, sizeof *e);
  e->kind = kind;
  e->handle = handle;
}

void sim_model_event_init(sim_event_t *e, uint8_t kind, void (*handle)(sim_event_t *))
{
  sim_event_init(e, kind, handle);
  e->model = 1;
}

void sim_queue_cancel(sim_event_t *e)
{
  if (e->queued_in >= IN_LANE)
    lane_remove(&lanes[e->queued_in - IN_LANE], e);
  e->queued_in = NOT_QUEUED;   /* a heap slot, if any, is now stale */
}

void sim_queue_insert_for(sim_event_t *e, uint16_t mote, sim_time_t when)
{
  sim_queue_cancel(e);
  e->time = when < now ? now : when;
  e->seq = next_seq++;
  e->mote = mote;
  for (size_t i = 0; i < N_LANES; i++) {
    if (e->time == now + lanes[i].delay) {
      e->queued_in = IN_LANE + (int32_t)i;
      lane_append(&lanes[i], e);
      return;
    }
  }
  if (heap_len == heap_cap) {
    heap_cap = heap_cap ? heap_cap * 2 : 1024;
    heap = sim_must_realloc(heap, heap_cap * sizeof *heap, "the event queue");
  }
  e->queued_in = IN_HEAP;
  heap[heap_len].time = e->time;
  heap[heap_len].seq = e->seq;
  heap[heap_len].e = e;
  heap_len++;
  sift_up(heap_len - 1);
}

void sim_queue_insert(sim_event_t *e, sim_time_t when)
{
  sim_queue_insert_for(e, sim_current_node, when);
}

size_t sim_queue_size(void)
{
  size_t n = 0;
  for (size_t i = 0; i < heap_len; i++)
    n += slot_live(&heap[i]);
  for (size_t i = 0; i < N_LANES; i++)
    for (sim_event_t *e = lanes[i].head; e; e = e->next)
      n++;
  return n;
}

int sim_queue_check(void)
{
  for (size_t i = 1; i < heap_len; i++)
    if (earlier(&heap[i], &heap[(i - 1) / 2])) {
      sim_set_error("event queue: heap slot %zu is earlier than its parent", i);
      return -1;
    }
  for (size_t i = 0; i < N_LANES; i++) {
    sim_event_t *prev = NULL;
    uint64_t n = 0;
    for (sim_event_t *e = lanes[i].head; e; prev = e, e = e->next) {
      if (++n > next_seq || e->queued_in != IN_LANE + (int32_t)i || e->prev != prev ||
          (prev && (prev->time > e->time || prev->seq > e->seq))) {
        sim_set_error("event queue: lane %zu is broken at its event %llu (mote %u, kind %u)", i,
                      (unsigned long long)n, e->mote, e->kind);
        return -1;
      }
    }
    if (lanes[i].tail != prev) {
      sim_set_error("event queue: lane %zu's tail is not its last event", i);
      return -1;
    }
  }
  return 0;
}

/* The next event to run, taken off the queue; NULL if none is due by `until`. */
static sim_event_t *take_next(sim_time_t until)
{
  sim_event_t *best = NULL;
  lane_t *from = NULL;
  heap_clean_top();
  if (heap_len > 0)
    best = heap[0].e;
  for (size_t i = 0; i < N_LANES; i++) {
    sim_event_t *e = lanes[i].head;
    if (e && (!best || order_key(e->time, e->seq) < order_key(best->time, best->seq))) {
      best = e;
      from = &lanes[i];
    }
  }
  if (!best || best->time > until)
    return NULL;
  if (from)
    lane_remove(from, best);
  else
    heap_pop();
  best->queued_in = NOT_QUEUED;
  return best;
}

static void run_event(sim_event_t *e)
{
  now = e->time;
  if (e->force || motes[e->mote].on) {
    uint64_t h = trace_hash;
    h = (h ^ (uint64_t)e->time) * FNV_PRIME;
    h = (h ^ e->mote) * FNV_PRIME;
    h = (h ^ e->kind) * FNV_PRIME;
    trace_hash = h;
    events_run++;
    if (trace_file)
      fprintf(trace_file, "%lld %u %u\n", (long long)e->time, e->mote, e->kind);
    sim_current_node = e->mote;
    /* Boots and deliveries run while the mote is off too: their handlers
     * count them when they happen; a task is counted by its id; a power
     * switch runs none of the mote's code. */
    if (e->kind != SIM_EV_BOOT && e->kind != SIM_EV_RADIO_RX && e->kind != SIM_EV_TASK &&
        e->kind != SIM_EV_POWER)
      sim_energy_event(e->mote, e->kind);
    e->handle(e);
  }
}

int sim_run_next_event(void)
{
  sim_event_t *e = take_next(INT64_MAX);
  if (!e)
    return 0;
  run_event(e);
  return 1;
}

uint64_t sim_run_until(sim_time_t until)
{
  uint64_t before = events_run;
  sim_event_t *e;
  while (!stop_requested && (e = take_next(until)) != NULL)
    run_event(e);
  if (stop_requested)
    stop_requested = 0;   /* time stays where the model asked to stop */
  else if (now < until)
    now = until;
  return events_run - before;
}

void sim_request_stop(void) { stop_requested = 1; }

uint64_t sim_events_run(void) { return events_run; }
uint64_t sim_trace_hash(void) { return trace_hash; }
void sim_trace_to(FILE *f) { trace_file = f; }

/* ---- motes ------------------------------------------------------------- */

static void boot_handle(sim_event_t *e)
{
  mote_t *m = &motes[e->mote];
  m->on = 1;
  m->booted = 1;
  sim_energy_power(e->mote, 1);
  sim_energy_event(e->mote, SIM_EV_BOOT);
  sim_main_start_mote();
}

void sim_mote_boot_at(int mote, sim_time_t when)
{
  mote_t *m = &motes[mote];
  sim_model_event_init(&m->boot_event, SIM_EV_BOOT, boot_handle);
  m->boot_event.force = 1;
  m->boot_time = when;
  sim_queue_insert_for(&m->boot_event, (uint16_t)mote, when);
}

sim_time_t sim_mote_boot_time(int mote) { return motes[mote].boot_time; }
int sim_mote_is_on(int mote) { return motes[mote].on; }

void sim_mote_turn_off(int mote)
{
  if (!motes[mote].on)
    return;
  motes[mote].on = 0;
  sim_radio_mote_off(mote);
  sim_energy_power(mote, 0);
}

/* Takes the queued events of the mote's firmware off the queue: they live
 * in its module variables, which a reboot is about to clear (a lane event's
 * links with them). A heap slot only goes stale, as on a cancel. */
static void drop_firmware_events(int mote)
{
  for (size_t i = 0; i < heap_len; i++) {
    sim_event_t *e = heap[i].e;
    if (slot_live(&heap[i]) && e->mote == mote && !e->model)
      e->queued_in = NOT_QUEUED;
  }
  for (size_t i = 0; i < N_LANES; i++) {
    sim_event_t *next;
    for (sim_event_t *e = lanes[i].head; e; e = next) {
      next = e->next;
      if (e->mote == mote && !e->model)
        sim_queue_cancel(e);
    }
  }
}

void sim_mote_turn_on(int mote)
{
  mote_t *m = &motes[mote];
  if (m->on || !m->booted)
    return;
  uint16_t caller = sim_current_node;
  m->on = 1;
  m->reboots++;
  sim_energy_power(mote, 1);
  drop_firmware_events(mote);
  sim_radio_mote_reset(mote);
  sim_serial_mote_reset(mote);
  for (int i = 0; i < sim_plugin_count(); i++)
    if (sim_plugin(i)->mote_reset)
      sim_plugin(i)->mote_reset(mote);
  sim_current_node = (uint16_t)mote;
  sim_main_reset_mote();
  sim_energy_event(mote, SIM_EV_BOOT);
  sim_main_start_mote();
  sim_current_node = caller;
}

uint32_t sim_mote_reboots(int mote) { return motes[mote].reboots; }

void sim_mote_set_clock_offset(int mote, uint32_t ticks) { motes[mote].clock_offset = ticks; }
uint32_t sim_mote_clock_offset(int mote) { return motes[mote].clock_offset; }

#define TICKS_PER_MILLI (SIM_TICKS_PER_SEC / 1024)

uint32_t sim_mote_millis(int mote)
{
  return (uint32_t)(now / TICKS_PER_MILLI) + motes[mote].clock_offset;
}

sim_time_t sim_millis_to_time(uint64_t ticks_from_now)
{
  /* The counter increments at multiples of TICKS_PER_MILLI of simulated time. */
  sim_time_t boundary = (now / TICKS_PER_MILLI) * TICKS_PER_MILLI;
  return boundary + (sim_time_t)ticks_from_now * TICKS_PER_MILLI;
}

/* ---- dbg channels ------------------------------------------------------ */

#define MAX_CHANNELS 32

static struct { char name[32]; FILE *f; } channels[MAX_CHANNELS];
static int n_channels;

int sim_add_channel(const char *name, FILE *f)
{
  if (n_channels == MAX_CHANNELS || strlen(name) >= sizeof channels[0].name)
    return -1;
  strcpy(channels[n_channels].name, name);
  channels[n_channels].f = f;
  n_channels++;
  return 0;
}

int sim_remove_channel(const char *name, FILE *f)
{
  for (int i = 0; i < n_channels; i++) {
    if (strcmp(channels[i].name, name) == 0 && channels[i].f == f) {
      channels[i] = channels[--n_channels];
      return 0;
    }
  }
  return -1;
}

static int channel_listed(const char *list, const char *name)
{
  size_t n = strlen(name);
  for (const char *p = list; *p;) {
    const char *end = strchr(p, ',');
    size_t len = end ? (size_t)(end - p) : strlen(p);
    if (len == n && strncmp(p, name, n) == 0)
      return 1;
    if (!end)
      break;
    p = end + 1;
  }
  return 0;
}

void sim_dbg(const char *list, const char *fmt, ...)
{
  for (int i = 0; i < n_channels; i++) {
    if (!channel_listed(list, channels[i].name))
      continue;
    va_list ap;
    va_start(ap, fmt);
    fprintf(channels[i].f, "DEBUG (%u): ", sim_current_node);
    vfprintf(channels[i].f, fmt, ap);
    va_end(ap);
    fflush(channels[i].f);
  }
}

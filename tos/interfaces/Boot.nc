/* TEP 107: signalled once, after every Init has run and interrupts are on. */
interface Boot {
  event void booted();
}

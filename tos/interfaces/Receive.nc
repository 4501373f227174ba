#include <message.h>

/* TEP 116 buffer swap: the handler returns a free buffer, which the layer below
 * keeps in place of msg. */
interface Receive {
  event message_t* receive(message_t* msg, void* payload, uint8_t len);
}

#include <message.h>

interface Packet {
  command void clear(message_t* msg);
  command uint8_t payloadLength(message_t* msg);
  command void setPayloadLength(message_t* msg, uint8_t len);
  command uint8_t maxPayloadLength();
  /* NULL when len exceeds maxPayloadLength(). */
  command void* getPayload(message_t* msg, uint8_t len);
}

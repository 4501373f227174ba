"""The base class that `nescc-mig python` output extends.

mig writes, for each nx_struct, a subclass whose accessors call
getUIntElement / getSIntElement / setUIntElement / setSIntElement with bit
offsets and widths; nx types are big-endian, and this class does the bit
arithmetic on the message's bytes.
"""


class Message:
    def __init__(self, data=b"", addr=None, gid=None, base_offset=0, data_length=None):
        if isinstance(data, str):
            data = data.encode("latin-1")
        if data_length is None:
            data_length = len(data)
        if len(data) < base_offset + data_length:
            data = bytes(data) + bytes(base_offset + data_length - len(data))
        self.data = bytearray(data)
        self.addr = addr
        self.gid = gid
        self.base_offset = base_offset
        self.data_length = data_length
        self.amType = None

    def amTypeSet(self, am_type):
        self.amType = am_type

    def amTypeGet(self):
        return self.amType

    def dataGet(self):
        return bytes(self.data[self.base_offset:self.base_offset + self.data_length])

    def _check(self, offset, length):
        if offset < 0 or length <= 0 or offset + length > 8 * self.data_length:
            raise IndexError("bits %d..%d outside a %d-byte message"
                             % (offset, offset + length - 1, self.data_length))

    def getUIntElement(self, offset, length, big_endian=1):
        self._check(offset, length)
        start = 8 * self.base_offset + offset
        if start % 8 == 0 and length % 8 == 0:
            raw = self.data[start // 8:(start + length) // 8]
            return int.from_bytes(raw, "big" if big_endian else "little")
        value = 0
        for i in range(length):      # bit fields: most significant bit first
            bit = start + i
            value = (value << 1) | ((self.data[bit // 8] >> (7 - bit % 8)) & 1)
        return value

    def getSIntElement(self, offset, length, big_endian=1):
        value = self.getUIntElement(offset, length, big_endian)
        return value - (1 << length) if value >> (length - 1) else value

    def setUIntElement(self, offset, length, value, big_endian=1):
        self._check(offset, length)
        value &= (1 << length) - 1
        start = 8 * self.base_offset + offset
        if start % 8 == 0 and length % 8 == 0:
            raw = value.to_bytes(length // 8, "big" if big_endian else "little")
            self.data[start // 8:(start + length) // 8] = raw
            return
        for i in range(length):
            bit = start + i
            mask = 1 << (7 - bit % 8)
            if (value >> (length - 1 - i)) & 1:
                self.data[bit // 8] |= mask
            else:
                self.data[bit // 8] &= ~mask & 0xFF

    def setSIntElement(self, offset, length, value, big_endian=1):
        self.setUIntElement(offset, length, value, big_endian)

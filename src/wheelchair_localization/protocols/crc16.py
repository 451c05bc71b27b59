"""CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no
final XOR), the checksum of ANPP data and of our encoder board's frames."""
import binascii

CCITT_FALSE_INITIAL = 0xFFFF


def crc16_ccitt_false(data):
    """CRC of `data` (bytes-like); crc16_ccitt_false(b'123456789') == 0x29B1."""
    return binascii.crc_hqx(data, CCITT_FALSE_INITIAL)

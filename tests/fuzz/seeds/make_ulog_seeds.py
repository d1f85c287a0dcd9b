#!/usr/bin/env python3
"""Writes the ULog seed files of corpus/ulog (and one into corpus/position_log):
small logs laid out as PX4's spec says (docs.px4.io, "ULog File Format"),
valid and broken. Run from tests/fuzz: python3 seeds/make_ulog_seeds.py"""
import struct
from pathlib import Path


def header(version=1, start_us=123456):
    return b"ULog\x01\x12\x35" + bytes([version]) + struct.pack("<Q", start_us)


def msg(kind, body):
    return struct.pack("<HB", len(body), ord(kind)) + body


def flag_bits(appended_offset=0):
    body = bytearray(40)
    if appended_offset:
        body[8] = 1
        body[16:24] = struct.pack("<Q", appended_offset)
    return msg("B", bytes(body))


def info(key, value):
    return msg("I", bytes([len(key)]) + key.encode() + value)


POSITION = (b"vehicle_local_position:uint64_t timestamp;float x;float y;float z;"
            b"float[2] delta_xy;bool xy_valid;bool z_valid;pos_sample[2] samples;"
            b"uint8_t[6] _padding0;")
SAMPLE = b"pos_sample:float quality;uint8_t[3] _padding0;"
GPS = b"vehicle_gps_position:uint64_t timestamp;int32_t lat;int32_t lon;int32_t alt;uint8_t fix_type;"


def position_row(t_us, x, y, z, valid=1):
    r = struct.pack("<Qfff", t_us, x, y, z) + struct.pack("<ff", 0.25, -0.75)
    r += bytes([valid, 1]) + struct.pack("<f", 9.0) + b"\x7f" * 3 + struct.pack("<f", 0.5) + b"\x7f" * 3
    return r


def add(instance, msg_id, topic):
    return msg("A", bytes([instance]) + struct.pack("<H", msg_id) + topic)


def data(msg_id, row):
    return msg("D", struct.pack("<H", msg_id) + row)


def definitions():
    return (flag_bits() + info("char[3] sys_name", b"PX4") + msg("F", POSITION) + msg("F", SAMPLE)
            + msg("F", b"sensor_baro:uint64_t timestamp;float pressure;") + msg("F", GPS)
            + msg("P", bytes([len("float MPC_XY_VEL_MAX")]) + b"float MPC_XY_VEL_MAX" + struct.pack("<f", 12.0)))


def positions():
    body = add(0, 0, b"vehicle_local_position") + add(1, 1, b"vehicle_local_position")
    body += add(0, 2, b"sensor_baro")
    for k in range(8):
        body += data(0, position_row(1000000 + 100000 * k, 1.5 + k, -2.0 + 0.5 * k, 3.0, 1 if k != 5 else 0))
        if k % 3 == 0:
            body += data(1, position_row(1050000 + 100000 * k, 10.0 + k, 20.0, -5.0))
        body += data(2, struct.pack("<Qf", 1000000 + 100000 * k, 101325.0))
    body += msg("O", struct.pack("<H", 250))
    body += msg("L", b"6" + struct.pack("<Q", 5) + b"takeoff")
    return body


def gps():
    body = add(0, 3, b"vehicle_gps_position")
    for k in range(5):
        body += data(3, struct.pack("<Qiiib", 2000000 + 200000 * k, 473977419 + 100 * k, 85455938 + 50 * k,
                                     488000 + 10 * k, 3))
    return body


def main():
    out = Path("corpus/ulog")
    out.mkdir(parents=True, exist_ok=True)
    good = header() + definitions() + positions() + gps()
    (out / "two_instances.ulg").write_bytes(good)
    (out / "cut_mid_message.ulg").write_bytes(good[: len(good) - 7])
    (out / "cut_in_definitions.ulg").write_bytes(good[:60])
    (out / "header_only.ulg").write_bytes(header())
    # A size far past the end, a data message of an unsubscribed id, a nested
    # type that names itself.
    (out / "size_past_end.ulg").write_bytes(header() + struct.pack("<HB", 65535, ord("F")) + b"x:int8_t a;")
    (out / "unsubscribed.ulg").write_bytes(header() + definitions() + data(9, b"\0" * 16))
    (out / "self_nested.ulg").write_bytes(header() + flag_bits() + msg("F", b"loop:loop inner;uint64_t timestamp;")
                                          + add(0, 0, b"loop"))
    appended = header() + definitions() + positions()
    (out / "appended.ulg").write_bytes(header() + flag_bits(len(appended)) + appended[len(header()) + 43:]
                                       + b"\0" * 9)
    Path("corpus/position_log/local_position.ulg").write_bytes(good)


main()

"""Read a ballast MCAP recording with Python's `mcap` package and print a JSON summary.

Used by tests/mcap.rs. Decodes /scene with `mcap-protobuf-support` when it is installed
(from the FileDescriptorSet stored in the file) and /curve as JSON.
"""
import json
import struct
import sys

from mcap.reader import make_reader

try:
    from mcap_protobuf.decoder import DecoderFactory
except ImportError:  # scene messages are then only counted
    DecoderFactory = None


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def main(path):
    counts, schemas = {}, {}
    scenes, last_curve = [], None
    with open(path, "rb") as f:
        factories = [DecoderFactory()] if DecoderFactory else []
        reader = make_reader(f, decoder_factories=factories)
        summary = reader.get_summary()
        for channel in summary.channels.values():
            schemas[channel.topic] = summary.schemas[channel.schema_id].name
        for schema, channel, message in reader.iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic == "/curve":
                last_curve = json.loads(message.data)
            elif channel.topic == "/scene" and DecoderFactory:
                decode = factories[0].decoder_for(channel.message_encoding, schema)
                update = decode(message.data)
                ent = next(e for e in update.entities if e.id == "spheres")
                # f64 bit patterns, so the comparison is exact
                scenes.append(
                    [
                        [bits(s.pose.position.x), bits(s.pose.position.y),
                         bits(s.pose.position.z), bits(s.size.x)]
                        for s in ent.spheres
                    ]
                )
    out = {"counts": counts, "schemas": schemas, "last_curve": last_curve,
           "protobuf": bool(DecoderFactory)}
    if scenes:
        out["first_spheres"], out["last_spheres"] = scenes[0], scenes[-1]
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])

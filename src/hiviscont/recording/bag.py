"""ROS 2 bags in MCAP, without ROS: definitions, writing, reading and a recording's summary.

A bag is written the way rosbag2's MCAP storage writes one: header profile ``ros2``, one schema
per message type named ``pkg/msg/Type`` with encoding ``ros2msg`` (the type's .msg text followed
by every type it uses, each after a line of 80 ``=`` and ``MSG: pkg/msg/Type``), one channel per
topic with message encoding ``cdr``, and the messages exactly as they came off the wire. The
publishers' QoS is kept in each channel's metadata (``reliability``, ``durability``, ``depth``)
so that a player can offer the same (latched topics stay latched).
"""

from __future__ import annotations

import os
import re
import struct
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

PRIMITIVE_TYPES = frozenset({"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
                             "int32", "uint32", "int64", "uint64", "string", "wstring"})
DEFINITION_DELIMITER = "=" * 80
SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
PROFILE = "ros2"


class BagError(Exception):
    """A bag that cannot be read or written as asked; the message says why, for a person."""


# ----------------------------------------------------------------------------------- definitions

def _normalise_type(type_name: str) -> tuple[str, str]:
    """("pkg", "Type") of "pkg/msg/Type" or "pkg/Type"."""
    parts = type_name.strip().split("/")
    if len(parts) == 3 and parts[1] == "msg":
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise BagError(f"{type_name!r} is not a message type name (pkg/msg/Type)")


def interface_prefixes() -> list[Path]:
    """Install prefixes whose share/<pkg>/msg/ hold .msg files: the ament prefixes, then this Python's."""
    prefixes = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(Path(sys.prefix))
    return prefixes


def _msg_file(package: str, name: str, prefixes: Iterable[Path]) -> Path:
    for prefix in prefixes:
        candidate = prefix / "share" / package / "msg" / f"{name}.msg"
        if candidate.is_file():
            return candidate
    raise BagError(f"no definition of {package}/msg/{name}: {name}.msg is in none of "
                   f"share/{package}/msg under the ament prefixes (source scripts/env.sh)")


def _field_types(text: str, package: str) -> list[tuple[str, str]]:
    """The message types (pkg, Type) a .msg text's fields use, in order of appearance."""
    used = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or len(line.split()) < 2:
            continue
        kind = line.split()[0]
        kind = re.sub(r"\[[^\]]*\]$", "", kind)  # arrays: T[], T[3], T[<=3]
        kind = kind.split("<=", 1)[0]  # bounded strings: string<=10
        if kind in PRIMITIVE_TYPES:
            continue
        used.append(_normalise_type(kind) if "/" in kind else (package, kind))
    return used


def message_definition(type_name: str, prefixes: Iterable[Path] | None = None) -> str:
    """The complete ``ros2msg`` definition of a type: its .msg text, then each dependency's."""
    prefixes = list(prefixes) if prefixes is not None else interface_prefixes()
    package, name = _normalise_type(type_name)
    root = _msg_file(package, name, prefixes).read_text()
    parts = [root.rstrip("\n")]
    seen = {(package, name)}
    pending = list(reversed(_field_types(root, package)))
    while pending:  # depth first, in the order fields appear
        dependency = pending.pop()
        if dependency in seen:
            continue
        seen.add(dependency)
        text = _msg_file(*dependency, prefixes).read_text()
        parts.append(f"{DEFINITION_DELIMITER}\nMSG: {dependency[0]}/msg/{dependency[1]}\n{text.rstrip(chr(10))}")
        pending.extend(reversed(_field_types(text, dependency[0])))
    return "\n".join(parts) + "\n"


# ---------------------------------------------------------------------------------------- writing

@dataclass
class Qos:
    """What a player needs of a topic's publishers' QoS."""

    reliability: str = "reliable"  # or best_effort
    durability: str = "volatile"  # or transient_local
    depth: int = 10

    def metadata(self) -> dict[str, str]:
        return {"reliability": self.reliability, "durability": self.durability, "depth": str(self.depth)}

    @classmethod
    def from_metadata(cls, metadata: dict[str, str]) -> Qos:
        try:
            depth = max(1, int(metadata.get("depth", "10")))
        except ValueError:
            depth = 10
        return cls(metadata.get("reliability", "reliable"), metadata.get("durability", "volatile"), depth)


class BagWriter:
    """Serialized (CDR) messages into an MCAP file in the ROS 2 bag layout."""

    def __init__(self, path: Path, compression: str = "zstd", chunk_size: int = 4 * 1024 * 1024,
                 prefixes: Iterable[Path] | None = None) -> None:
        from mcap.writer import CompressionType, Writer

        compressions = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
        if compression not in compressions:
            raise BagError(f"compression must be one of {', '.join(compressions)}, got {compression!r}")
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._prefixes = list(prefixes) if prefixes is not None else interface_prefixes()
        self._file = open(self.path, "wb")
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=compressions[compression])
        self._writer.start(profile=PROFILE, library="hiviscont")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._sequence: dict[int, int] = {}
        self.missing_definitions: list[str] = []
        self.message_count = 0
        self._closed = False

    def channel(self, topic: str, type_name: str, qos: Qos | None = None) -> int:
        """The channel id of a topic, registering it (and its type's schema) the first time."""
        if topic in self._channels:
            return self._channels[topic]
        package, name = _normalise_type(type_name)
        full_name = f"{package}/msg/{name}"
        if full_name not in self._schemas:
            try:
                definition = message_definition(full_name, self._prefixes)
            except BagError:
                # as rosbag2 does: the messages are still recorded, a decoder just cannot be built
                definition = ""
                self.missing_definitions.append(full_name)
            self._schemas[full_name] = self._writer.register_schema(full_name, SCHEMA_ENCODING, definition.encode())
        channel_id = self._writer.register_channel(topic, MESSAGE_ENCODING, self._schemas[full_name],
                                                   (qos or Qos()).metadata())
        self._channels[topic] = channel_id
        return channel_id

    def write(self, channel_id: int, data: bytes, log_time_ns: int | None = None,
              publish_time_ns: int | None = None) -> None:
        log_time_ns = time.time_ns() if log_time_ns is None else int(log_time_ns)
        sequence = self._sequence.get(channel_id, 0)
        self._sequence[channel_id] = sequence + 1
        self._writer.add_message(channel_id, log_time_ns, bytes(data),
                                 log_time_ns if publish_time_ns is None else int(publish_time_ns), sequence)
        self.message_count += 1

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._writer.finish()
        self._file.flush()
        os.fsync(self._file.fileno())
        self._file.close()

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()


# ---------------------------------------------------------------------------------------- reading

@dataclass
class RecordedMessage:
    topic: str
    type: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes
    qos: Qos


@dataclass
class TopicSummary:
    topic: str
    type: str
    count: int = 0
    first_ns: int | None = None
    last_ns: int | None = None
    qos: Qos = field(default_factory=Qos)

    @property
    def rate_hz(self) -> float | None:
        """Mean rate between the topic's first and last message."""
        if self.count < 2 or self.first_ns is None or self.last_ns is None or self.last_ns <= self.first_ns:
            return None
        return (self.count - 1) / ((self.last_ns - self.first_ns) / 1e9)


@dataclass
class BagSummary:
    path: Path
    size_bytes: int
    profile: str
    library: str
    complete: bool  # False: no summary section (the recorder did not finish), read by scanning
    start_ns: int | None
    end_ns: int | None
    topics: list[TopicSummary]

    @property
    def duration_s(self) -> float:
        return 0.0 if self.start_ns is None or self.end_ns is None else (self.end_ns - self.start_ns) / 1e9

    @property
    def message_count(self) -> int:
        return sum(topic.count for topic in self.topics)

    def topic(self, name: str) -> TopicSummary | None:
        return next((topic for topic in self.topics if topic.topic == name), None)

    def as_dict(self) -> dict:
        return {"path": str(self.path), "size_bytes": self.size_bytes, "profile": self.profile,
                "complete": self.complete, "duration_s": round(self.duration_s, 3),
                "message_count": self.message_count,
                "topics": {t.topic: {"type": t.type, "count": t.count,
                                     "rate_hz": None if t.rate_hz is None else round(t.rate_hz, 3),
                                     **t.qos.metadata()} for t in self.topics}}


def resolve_bag(path: str | Path) -> Path:
    """The MCAP file of a path: the file itself, or the only .mcap in a rosbag2 bag folder."""
    path = Path(path)
    if path.is_dir():
        files = sorted(path.glob("*.mcap"))
        if len(files) != 1:
            raise BagError(f"{path} is a folder with {len(files)} .mcap files; name one of them"
                           if files else f"{path} is a folder without an .mcap file")
        return files[0]
    if not path.exists():
        raise BagError(f"{path}: no such file")
    return path


def _open_reader(path: Path):
    from mcap.exceptions import McapError
    from mcap.reader import SeekingReader

    from mcap.exceptions import InvalidMagic

    if path.stat().st_size == 0:
        raise BagError(f"{path} is empty, not an MCAP file")
    stream = open(path, "rb")
    try:
        reader = SeekingReader(stream)
        header = reader.get_header()
    except InvalidMagic:
        stream.close()
        raise BagError(f"{path} is not an MCAP file (it does not start with the MCAP magic bytes)") from None
    except (McapError, struct.error, EOFError, ValueError) as error:
        stream.close()
        raise BagError(f"{path} is not a readable MCAP file ({error or type(error).__name__})") from None
    return stream, reader, header


def _summary_or_none(reader):
    """The summary section, or None for a file whose writer never finished (no footer)."""
    from mcap.exceptions import McapError

    try:
        return reader.get_summary()
    except (McapError, struct.error, EOFError, ValueError, OSError):
        return None


def _scan(path: Path) -> Iterator[tuple]:
    """(schema, channel, message) in file order, stopping quietly where an unfinished file ends."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader

    with open(path, "rb") as stream:
        iterator = NonSeekingReader(stream).iter_messages(log_time_order=False)
        while True:
            try:
                item = next(iterator)
            except StopIteration:
                return
            except (McapError, struct.error, EOFError, ValueError):
                return  # the tail a killed recorder left half-written
            yield item


def _first_last_from_indexes(stream, summary) -> dict[int, tuple[int, int]]:
    """Per channel, the first and last log time, from the message indexes (no chunk is decompressed)."""
    from mcap.records import MessageIndex
    from mcap.stream_reader import StreamReader

    times: dict[int, tuple[int, int]] = {}
    for chunk_index in summary.chunk_indexes:
        for channel_id, offset in chunk_index.message_index_offsets.items():
            stream.seek(offset)
            record = next(StreamReader(stream, skip_magic=True).records)
            if not isinstance(record, MessageIndex) or not record.records:
                continue
            logged = [log_time for log_time, _offset in record.records]
            low, high = min(logged), max(logged)
            if channel_id in times:
                low, high = min(low, times[channel_id][0]), max(high, times[channel_id][1])
            times[channel_id] = (low, high)
    return times


def summarise(path: str | Path) -> BagSummary:
    """Duration, and per topic its type, message count, first and last time, rate and QoS."""
    path = resolve_bag(path)
    stream, reader, header = _open_reader(path)
    try:
        summary = _summary_or_none(reader)
        topics: dict[int, TopicSummary] = {}
        if summary is not None and summary.statistics is not None:
            counts = summary.statistics.channel_message_counts
            times = _first_last_from_indexes(stream, summary)
            for channel_id, channel in summary.channels.items():
                schema = summary.schemas.get(channel.schema_id)
                first, last = times.get(channel_id, (None, None))
                topics[channel_id] = TopicSummary(channel.topic, schema.name if schema else "", counts.get(channel_id, 0),
                                                  first, last, Qos.from_metadata(dict(channel.metadata)))
            start = summary.statistics.message_start_time if summary.statistics.message_count else None
            end = summary.statistics.message_end_time if summary.statistics.message_count else None
            complete = True
        else:
            start = end = None
            for schema, channel, message in _scan(path):
                topic = topics.get(channel.id)
                if topic is None:
                    topic = topics[channel.id] = TopicSummary(channel.topic, schema.name if schema else "",
                                                              qos=Qos.from_metadata(dict(channel.metadata)))
                topic.count += 1
                topic.first_ns = message.log_time if topic.first_ns is None else min(topic.first_ns, message.log_time)
                topic.last_ns = message.log_time if topic.last_ns is None else max(topic.last_ns, message.log_time)
                start = message.log_time if start is None else min(start, message.log_time)
                end = message.log_time if end is None else max(end, message.log_time)
            complete = False
    finally:
        stream.close()
    return BagSummary(path, path.stat().st_size, header.profile, header.library, complete, start, end,
                      sorted(topics.values(), key=lambda t: t.topic))


def check_topics(summary: BagSummary, topics: Iterable[str] | None) -> list[str] | None:
    """The asked topics, each one the bag holds; None for all of them."""
    if not topics:
        return None
    asked = list(topics)
    unknown = [name for name in asked if summary.topic(name) is None]
    if unknown:
        raise BagError(f"{summary.path} has no topic {', '.join(unknown)} (it has "
                       f"{', '.join(t.topic for t in summary.topics) or 'none'})")
    return asked


def read_messages(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[RecordedMessage]:
    """The bag's messages in log-time order (file order for an unfinished file)."""
    path = resolve_bag(path)
    wanted = set(topics) if topics else None
    stream, reader, _header = _open_reader(path)
    try:
        if _summary_or_none(reader) is not None:
            items = reader.iter_messages(topics=list(wanted) if wanted else None, log_time_order=True)
        else:
            items = (item for item in _scan(path) if wanted is None or item[1].topic in wanted)
        for schema, channel, message in items:
            yield RecordedMessage(channel.topic, schema.name if schema else "", message.log_time,
                                  message.publish_time, message.data, Qos.from_metadata(dict(channel.metadata)))
    finally:
        stream.close()


def playback_offsets(messages: Iterable[RecordedMessage], rate: float = 1.0) -> Iterator[tuple[float, RecordedMessage]]:
    """(seconds after the first message at which to publish, message), at `rate` times recorded speed."""
    if not rate > 0:
        raise BagError(f"the playback rate must be > 0, got {rate}")
    first = None
    for message in messages:
        if first is None:
            first = message.log_time_ns
        yield (message.log_time_ns - first) / 1e9 / rate, message


# --------------------------------------------------------------------------------------- printing

def _size(size: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if size < 1024 or unit == "GiB":
            return f"{size:.1f} {unit}" if unit != "B" else f"{size} B"
        size /= 1024
    return f"{size} B"


def _stamp(ns: int | None) -> str:
    if ns is None:
        return "-"
    return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(ns / 1e9)) + f".{ns % 1_000_000_000 // 1_000_000:03d}"


def format_summary(summary: BagSummary) -> str:
    state = "complete" if summary.complete else "unfinished (no summary section; read by scanning)"
    lines = [f"File:      {summary.path}",
             f"Size:      {_size(summary.size_bytes)}",
             f"Storage:   mcap, profile {summary.profile or '-'}, {state}",
             f"Duration:  {summary.duration_s:.3f} s",
             f"Start:     {_stamp(summary.start_ns)}",
             f"End:       {_stamp(summary.end_ns)}",
             f"Messages:  {summary.message_count}",
             f"Topics:    {len(summary.topics)}"]
    if summary.topics:
        width_topic = max(len(t.topic) for t in summary.topics)
        width_type = max(len(t.type) for t in summary.topics)
        for topic in summary.topics:
            rate = "-" if topic.rate_hz is None else f"{topic.rate_hz:.2f} Hz"
            lines.append(f"  {topic.topic:<{width_topic}}  {topic.type:<{width_type}}  {topic.count:>7} msgs  "
                         f"{rate:>10}  {topic.qos.reliability}, {topic.qos.durability}")
    return "\n".join(lines)

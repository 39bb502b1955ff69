"""A foreign DDS client of `morphogrid run`: a reader of mg_ground_status
made with PyPI's cyclonedds 11.0.1 (Cyclone DDS 11), for
tests/integration/run/foreign_client_test.cc.

The type is written by hand after proto/idl/ground.idl, with the same
names and kinds, except that Python's `uint8` is the XTypes 1.3 kind
TK_UINT8 where morphogrid's idlc 0.10.2 has TK_BYTE: the type ids differ,
Cyclone 0.10.2 asks for the type object and crashes (SIGSEGV) parsing the
reply. The test checks that `morphogrid run` survives this.

usage: foreign_ground_status_reader.py DOMAIN SECONDS

Runs for at most SECONDS (the test also ends it with SIGTERM once the run
is over), printing "reader: ready on domain D" once its reader exists and
"reader: done, N samples" at the end. It refuses to start without
CYCLONEDDS_URI: Cyclone's default configuration would send multicast on
the machine's network; the test hands it a loopback-only one.
"""
import os
import signal
import sys
import time
from dataclasses import dataclass

import importlib.metadata

from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.annotations import appendable, key
from cyclonedds.idl.types import float64, int32, int64, uint8
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic


@dataclass
@appendable
class GroundStatus(IdlStruct, typename="mg::idl::GroundStatus"):
    experiment: int64
    key("experiment")
    ground: str
    key("ground")
    experiment_name: str
    state: uint8
    tournaments: int64
    tournaments_total: int64
    evaluated: int32
    valid: int32
    best: float64
    mean: float64
    message: str


def main():
    if len(sys.argv) != 3:
        print(__doc__.split("usage: ")[1].split("\n")[0], file=sys.stderr)
        return 2
    if not os.environ.get("CYCLONEDDS_URI"):
        print("reader: CYCLONEDDS_URI is not set; refusing Cyclone's default (multicast) configuration",
              file=sys.stderr)
        return 2
    domain, seconds = int(sys.argv[1]), float(sys.argv[2])
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    participant = DomainParticipant(domain)
    reader = DataReader(participant, Topic(participant, "mg_ground_status", GroundStatus))
    print("reader: cyclonedds", importlib.metadata.version("cyclonedds"), flush=True)
    print("reader: ready on domain", domain, flush=True)
    samples = 0
    deadline = time.monotonic() + seconds
    while not stop and time.monotonic() < deadline:
        for sample in reader.take(N=100):
            samples += 1
            if samples <= 3:
                print("reader: sample", sample, flush=True)
        time.sleep(0.1)
    print("reader: done,", samples, "samples", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

import sys, zenoh
sys.path.insert(0, "python")  # run from the repository root: python/quadleg_ipc.py is generated from the Rust messages
from quadleg_ipc import decode_telemetry
limit = int(sys.argv[1]) if len(sys.argv) > 1 else None  # stop after this many samples
conf = zenoh.Config()
conf.insert_json5("mode", '"client"')
conf.insert_json5("connect/endpoints", '["tcp/127.0.0.1:7447"]')
with zenoh.open(conf) as session:
    subscriber, printed = session.declare_subscriber("quadleg/*/telemetry"), 0  # keep it referenced
    for sample in subscriber:  # one message holds one or more samples
        for r in decode_telemetry(sample.payload.to_bytes())[: limit - printed if limit else None]:
            print(f"{sample.key_expr} seq={r.seq} t={r.t:.3f} q={r.q} rmse_norm={r.rmse_norm:.6f}", flush=True)
            printed += 1
        if limit and printed >= limit:
            break

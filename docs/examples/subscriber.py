import struct, sys, zenoh

RECORD = struct.Struct("<IIQQd27ddd")  # version, controller, seq, tick, t, 9×3 vectors, rmse_norm, energy
limit = int(sys.argv[1]) if len(sys.argv) > 1 else None
conf = zenoh.Config()
conf.insert_json5("mode", '"client"')
conf.insert_json5("connect/endpoints", '["tcp/127.0.0.1:7447"]')
with zenoh.open(conf) as session:
    subscriber = session.declare_subscriber("quadleg/*/telemetry")  # keep it referenced
    for n, sample in enumerate(subscriber):
        for r in RECORD.iter_unpack(sample.payload.to_bytes()):
            print(f"{sample.key_expr} seq={r[2]} t={r[4]:.3f} q={r[5:8]} rmse_norm={r[32]:.6f}", flush=True)
        if limit and n + 1 >= limit:
            break

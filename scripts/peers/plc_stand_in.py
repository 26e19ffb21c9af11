"""pymodbus standing in for the PLC: a Modbus TCP server whose holding registers hold an
input image this script encodes itself from the documented map; SDU's client must decode
exactly that (`sdu io read`), and `sdu run` must write a moving heartbeat and end with
every output off. Like the PLC program docs/io.md asks for, it echoes every heartbeat it
receives in `heartbeat_echo` (the controller supervises the echo: PlcHeartbeatLost) and
leaves `watchdog_tripped` clear.

  python plc_stand_in.py SDU_BINARY"""

import json
import subprocess
import sys
import threading
import time

from pymodbus.client import ModbusTcpClient
from pymodbus.server import StartTcpServer
from pymodbus.simulator import DataType, SimData, SimDevice

from common import Fail, run_main, check, free_port, sdu_map

UNITS = ("fl", "fr", "rl", "rr")


def main(sdu):
    points, inputs, outputs = sdu_map(sdu)
    size = max(inputs["start"] + inputs["count"], outputs["start"] + outputs["count"])
    hb_at = points[(None, "heartbeat")]["address"]
    echo_at = points[(None, "heartbeat_echo")]["address"]
    echoed = []

    async def plc_program(func_code, start, address, count, registers, values):
        # The PLC program's heartbeat echo: a write that carries the heartbeat puts the same
        # value into heartbeat_echo before the next request is served (docs/io.md).
        if values is not None and address <= hb_at < address + len(values):
            registers[echo_at - start] = values[hb_at - address]
            echoed.append(values[hb_at - address])
        return None

    # One shared block of holding registers, protocol address n = register n; device id 0
    # answers every unit id (SDU's default is 255).
    device = SimDevice(0, simdata=SimData(0, count=size, values=0, datatype=DataType.REGISTERS),
                       action=plc_program)
    port = free_port()
    threading.Thread(target=lambda: StartTcpServer(context=device, address=("127.0.0.1", port)),
                     daemon=True).start()
    client = ModbusTcpClient("127.0.0.1", port=port)
    for _ in range(100):
        if client.connect():
            break
        time.sleep(0.05)
    check(client.connected, f"pymodbus server up on port {port}")

    image = {}
    pots = [6912, 13824, 20736, 27648]  # 2.5, 5, 7.5, 10 V
    halls = [-5, 70000, -2147483645, 12]
    for i, u in enumerate(UNITS):
        image[points[(u, "pot")]["address"]] = pots[i]
        image[points[(u, "accel")]["address"]] = 16589  # 6 V
        h = halls[i] & 0xFFFFFFFF
        image[points[(u, "hall")]["address"]] = h >> 16
        image[points[(u, "hall")]["address"] + 1] = h & 0xFFFF
        status = 0
        for name, on in (("stepper_monitor", i == 0), ("stepper_alarm", i == 1),
                         ("motor_fault_led", i == 3)):
            if on:
                status |= 1 << points[(u, name)]["format"]["bit"]
        image[points[(u, "stepper_monitor")]["address"]] = status
    image[points[(None, "start")]["address"]] = 1 << points[(None, "start")]["format"]["bit"]
    image[points[(None, "heartbeat_echo")]["address"]] = 77
    for addr, v in image.items():
        client.write_registers(addr, [v])

    r = subprocess.run([sdu, "io", "read", "--io", f"modbus://127.0.0.1:{port}", "--format", "json",
                        "--set", "control.accel.fitted=true"],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"sdu io read exited 0 ({r.stderr.strip()})")
    got = json.loads(r.stdout)
    for i, u in enumerate(got["units"]):
        want_v = pots[i] * 10.0 / 27648
        check(abs(u["pot_v"] - want_v) < 1e-9, f"{u['unit']}: pot {u['pot_v']:.6f} V = raw {pots[i]}")
        check(u["hall_count"] == halls[i], f"{u['unit']}: hall {u['hall_count']}")
        check((u["stepper_monitor"], u["stepper_alarm"], u["motor_fault_led"])
              == (i == 0, i == 1, i == 3), f"{u['unit']}: status bits")
        check(u["io_errors"] == [], f"{u['unit']}: no failed channel")
    check(got["panel"]["start"] and not got["panel"]["estop_open"], "panel: start, e-stop closed")
    check(got["plc"]["heartbeat_echo"] == 77, "PLC heartbeat echo 77")

    r = subprocess.run([sdu, "run", "--io", f"modbus://127.0.0.1:{port}", "--duration", "0.5"],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"sdu run exited 0 ({r.stderr.strip()[-200:]})")
    regs = client.read_holding_registers(outputs["start"], count=outputs["count"]).registers
    at = lambda p: regs[p["address"] - outputs["start"]]
    hb = at(points[(None, "heartbeat")])
    check(hb >= 40, f"the heartbeat moved every tick: {hb} after 0.5 s at 100 Hz")
    regs_in = client.read_holding_registers(inputs["start"], count=inputs["count"]).registers
    at_in = lambda p: regs_in[p["address"] - inputs["start"]]
    check(at_in(points[(None, "heartbeat_echo")]) == hb and len(echoed) >= 40,
          f"the stand-in echoed every heartbeat ({len(echoed)} writes, last echo {at_in(points[(None, 'heartbeat_echo')])})")
    for u in UNITS:
        check(at(points[(u, "e_lock")]) == 0 and at(points[(u, "throttle")]) == 0
              and at(points[(u, "pulses")]) == 0, f"{u}: every output off at the end")
    client.close()


if __name__ == "__main__":
    run_main(main, sys.argv[1])
    print("plc_stand_in: all checks passed")

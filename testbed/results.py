"""What each benchmark of :mod:`testbed.bench` returns: its figures (as ``qsdc bench --json`` writes them) and the
table ``qsdc bench`` prints of them."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class BenchResult:
    """The figures of one benchmark.

    Attributes
    ----------
    figures : dict
        Name -> value (times in s unless the name says ``_ms`` / ``_us``, memory in MB), as the benchmark's
        docstring lists them; ``result[name]`` reads one.
    """

    figures: dict

    def __getitem__(self, name: str):
        return self.figures[name]

    def table(self) -> str:
        """The figures as the lines ``qsdc bench`` prints."""
        raise NotImplementedError

    def write_json(self, path) -> Path:
        """Write the figures to ``path`` as JSON; returns the path."""
        path = Path(path)
        path.write_text(json.dumps(self.figures, indent=2) + "\n")
        return path


def _cpu(per_role: dict) -> str:
    return ", ".join(f"{role} {v * 1e3:.2f} ms" for role, v in per_role.items())


class QuantumBench(BenchResult):
    """:func:`testbed.bench.bench_quantum`: one step of a 4-qubit local register, fast path vs qutip.mesolve."""

    def table(self) -> str:
        r = self.figures
        return "\n".join([
            f"4-qubit local register, one step of dt = {r['dt_s'] * 1e3:g} ms:",
            f"  fast path, first order : {r['fast_step_s'] * 1e6:10.1f} us per step",
            f"  fast path, exact       : {r['fast_exact_step_s'] * 1e6:10.1f} us per step",
            f"  qutip.mesolve          : {r['mesolve_step_s'] * 1e6:10.1f} us per step",
            f"  ratio mesolve / fast   : {r['ratio']:10.1f} (first order), {r['ratio_exact']:.1f} (exact)"])


class GridBench(BenchResult):
    """:func:`testbed.bench.bench_grid`: an in-process run's wall time and real-time factor."""

    def table(self) -> str:
        r = self.figures
        return "\n".join([
            f"{r['scenario']}, {r['controller']}, in process, exact expectations, {r['sim_s']:g} s simulated in "
            f"{r['steps']} steps:",
            f"  wall time          : {r['wall_s']:.2f} s ({r['step_us']:.0f} us per step)",
            f"  real-time factor   : {r['rtf']:.1f}x faster than real time"])


class RosBench(BenchResult):
    """:func:`testbed.bench.bench_ros`: a ROS run's step time against its floor, messages and CPU per step."""

    def table(self) -> str:
        r = self.figures
        lines = [f"{r['scenario']} with {r['controller']} as a ROS run: {r['ders']} DER nodes, {r['processes']} "
                 f"processes (up to {r['ders_per_process']} DERs each) on {r['hosts']} host(s), dt = "
                 f"{r['dt_s'] * 1e3:g} ms, {r['executor']} executor:",
                 f"  step                : {r['step_s'] * 1e3:.2f} ms  (real-time factor {r['rtf']:.2f})"]
        if "floor_step_s" in r:
            lines.append(f"  floor (no compute)  : {r['floor_step_s'] * 1e3:.2f} ms  "
                         f"(ratio floor/step {r['ratio_to_floor']:.2f})")
        lines.append(f"  messages per step   : {r['messages_per_step']:.0f} (recorded)")
        for label, key in (("CPU per step, run  ", "cpu_s_per_step"), ("CPU per step, floor", "floor_cpu_s_per_step")):
            if key in r:
                lines.append(f"  {label} : {_cpu(r[key])} (total {sum(r[key].values()) * 1e3:.2f} ms)")
        for label, key in (("bags, run  ", "bags"), ("bags, floor", "floor_bags")):
            if key in r:
                lines += bags_lines(label, r[key])
        return "\n".join(lines)


def bags_lines(label: str, bags: dict, most: int = 10) -> list[str]:
    """The lines of a ROS bench's ``bags`` figures (:func:`testbed.bench.bags_audit`): ``every published packet
    recorded (N)`` when no bag lacks one, else each bag's summary and the topics that lack some (at most ``most``
    per bag)."""
    audited = {name: b for name, b in bags.items() if "summary" in b}
    if not audited:
        return [f"  {label}         : not checked (no run recorder: no writer's final status was recorded)"]
    if not any(b["lost"] or b["unverified"] for b in audited.values()):
        return [f"  {label}         : every published packet recorded ({sum(b['published'] for b in audited.values())}"
                f", read back from " + ", ".join(f"{n}/: {b['published']} on {b['topics']} topics"
                                                 for n, b in audited.items()) + ")"]
    lines = [f"  {label}         : " + "; ".join(f"{n}/: {b['summary']}" + (
        f" (its sockets dropped {b['udp_drops']} datagrams)" if b.get("udp_drops") else "")
        for n, b in audited.items())]
    for name, b in audited.items():
        for topic, reasons in list(b["missing"].items())[:most]:
            lines.append(f"    {name}/ {topic}: " + "; ".join(f"steps {steps} ({r})" for r, steps in reasons.items()))
        if len(b["missing"]) > most:
            lines.append(f"    {name}/ ... and {len(b['missing']) - most} more topics")
    return lines


@dataclass(frozen=True)
class HostsBench(BenchResult):
    """:func:`testbed.bench.bench_hosts`: a multi-host plan in network namespaces.

    Attributes
    ----------
    plan : str
        The plan file measured (named in the table, not one of the figures).
    """

    plan: str = ""

    def table(self) -> str:
        r = self.figures
        return "\n".join([
            f"{self.plan}: {r['hosts']} hosts emulated in network namespaces, {r['processes']} processes, "
            f"{r['delay_ms']:g} ms and {r['loss']:.1%} loss between every two hosts:",
            f"  step                : {r['step_s'] * 1e3:.2f} ms  (real-time factor {r['rtf']:.2f}); "
            f"{r['disconnects']} 'did not answer' events; {r['wall_s']:.1f} s in all with start-up",
            f"  CPU per step (start-up included): {_cpu(r['cpu_s_per_step'])}"])


class ScaleBench(BenchResult):
    """:func:`testbed.bench.bench_scale`: ac-ring at several sizes in process, and composed ROS runs."""

    def table(self) -> str:
        r = self.figures
        lines = [f"ac-ring in process, {r['controller']}, {r['t_end_s']:g} s simulated per size, "
                 f"each size in a fresh process:",
                 f"  {'M':>4} {'DERs':>5} {'step (ms)':>10} {'RTF':>7} {'set-up (s)':>11} {'peak RSS (MB)':>14}"]
        for m, s in r["inproc"].items():
            lines.append(f"  {m:>4} {s['ders']:>5} {s['step_s'] * 1e3:10.3f} {s['rtf']:7.2f} {s['setup_s']:11.2f} "
                         f"{s['rss_mb']:14.0f}")
        a, b = r["exponent_between"]
        lines.append(f"  cost ~ DERs^{r['exponent']:.2f} between {a} and {b} DERs")
        lines.append("  ROS, composed, eavesdropper and recorder on: " + "; ".join(
            f"M = {m} ({s['ders']} DERs, {s['processes']} processes): RTF {s['rtf']:.2f}"
            for m, s in r["ros"].items()))
        return "\n".join(lines)


class MemoryBench(BenchResult):
    """:func:`testbed.bench.bench_memory`: resident memory through a long in-process run."""

    def table(self) -> str:
        r = self.figures
        return "\n".join([
            f"ac-ring, M = {r['microgrids']} ({r['ders']} DERs), {r['t_end_s']:g} s simulated in process "
            f"({r['rtf']:.2f}x real time), resident memory sampled during the steps:",
            f"  after set-up {r['rss_start_mb']:.0f} MB, at the end {r['rss_end_mb']:.0f} MB, largest "
            f"{r['rss_max_steps_mb']:.0f} MB: growth {r['growth_mb']:+.1f} MB "
            f"({r['growth_mb_per_sim_s'] * 1e3:+.2f} kB per simulated s)",
            f"  peak of the process, metrics over the streamed rows included: {r['rss_mb']:.0f} MB"])


class RosMemoryBench(BenchResult):
    """:func:`testbed.bench.bench_memory_ros`: every process's resident memory through a long ROS run."""

    def table(self) -> str:
        r = self.figures
        lines = [f"{r['scenario']} as a ROS run, {r['t_end_s']:g} s simulated in {r['wall_s']:.0f} s, "
                 f"resident memory of every process from 5 % of the steps to the end:"]
        for name, p in r["processes"].items():
            lines.append(f"  {name:<14} {p['start_mb']:7.1f} MB -> {p['end_mb']:7.1f} MB (largest {p['max_mb']:.1f}): "
                         f"{p['growth_mb']:+.1f} MB")
        for name, rec in r["recorded"].items():
            lines.append(f"  {name}: {rec['messages']} messages, {'complete' if rec['complete'] else 'NOT closed'}")
        p = r["packets"]
        lines.append(f"  channel packets: the {p['ders_reporting']} DERs published {p['published']}, the eavesdropper "
                     f"recorded {p['recorded']}" + ("" if p["published"] == p["recorded"] else "  <- NOT equal"))
        lines.append(f"  'did not answer' events of the plant: {r['disconnects']}")
        return "\n".join(lines)


class NetnsBench(BenchResult):
    """:func:`testbed.bench.bench_netns`: round trips and relay throughput of the emulated network."""

    def table(self) -> str:
        r = self.figures
        plain, shaped = r["plain_rtt_ms"], r["shaped_rtt_ms"]
        lines = [f"emulated hosts (network namespaces, a relay of {r['delay_ms']:g} ms each way on one link):",
                 f"  round trip, plain link  : median {plain['median']:.3f} ms, p99 {plain['p99']:.3f} ms",
                 f"  round trip, relay       : median {shaped['median']:.3f} ms, p99 {shaped['p99']:.3f} ms "
                 f"({r['added_ms']:+.3f} ms over 2 x the delay)"]
        for rate, f in r["relay"].items():
            lines.append(f"  relay at {rate:>7} frames/s: sent {f['sent']}, received {f['received']}, "
                         f"lost {f['lost']}, {f['cpu_us_per_frame']:.1f} us of relay CPU per frame")
        return "\n".join(lines)


class LinkBench(BenchResult):
    """:func:`testbed.bench.bench_link`: the link simulation's CPU cost, block level and per pulse."""

    def table(self) -> str:
        r = self.figures
        return "\n".join([
            f"link simulation ({r['link']}):",
            f"  block level     : {r['block_cpu_s'] * 1e3:.2f} ms CPU per block of {r['block_pulses']:.0e} pulses "
            f"({r['block_pulses_per_cpu_s']:.3g} pulses per CPU s; the first block, which measures Cascade on "
            f"its sub-blocks: {r['cascade_cpu_s']:.2f} s)",
            f"  per pulse       : {r['per_pulse_pulses_per_cpu_s']:.3g} pulses per CPU s ({r['per_pulse_pulses']} "
            f"pulses, {r['per_pulse_detections']} detections: density matrices, sifting, Cascade, Toeplitz)",
            f"  40 links at 1 GHz for 30 s, block level: {r['cost_40_links_1ghz_30s_s']:.3f} s CPU (goal < 1 s)"])


class KeysBench(BenchResult):
    """:func:`testbed.bench.bench_keys`: CPU per step of qsdc-keyed with stream keys and with one-time pads."""

    def table(self) -> str:
        r = self.figures
        base = r["step_us"]["stream"]
        lines = [f"{r['scenario']}, qsdc-keyed in process, {r['sim_s']:g} s ({r['steps']} steps, {r['links']} "
                 f"directed links), CPU per step (best of the runs):"]
        for name, us in r["step_us"].items():
            lines.append(f"  {name:<20}: {us:8.0f} us per step ({r['link_step_us'][name]:.1f} us per link; "
                         f"{us / base:.2f}x stream)")
        lines.append(f"  one tag of a 150-byte packet: Wegman-Carter {r['wc_tag_us']:.1f} us, HMAC-SHA256 "
                     f"{r['hmac_tag_us']:.1f} us")
        return "\n".join(lines)


def _cell(value, width: int) -> str:
    return f"{value:{width}.1f}" if value is not None else f"{'-':>{width}}"


class SoakBench(BenchResult):
    """:func:`testbed.bench.bench_soak`: every process's resident memory through long ROS runs across hosts,
    without faults and under chaos."""

    def table(self) -> str:
        r = self.figures
        lines = [f"soak: {r['duration_s']:g} s runs across hosts, resident memory of every process (MB); growth "
                 f"after warm-up: from {r['warmup_s']:g} s after each life's start to its end (limit "
                 f"{r['limit_mb']:g} MB); figures, samples and plot in {r['out']}"]
        for mode, m in r["modes"].items():
            lines.append(f"  {mode} ({m['faults']} faults, {m['wall_s']:.0f} s of wall time"
                         + (f"; invariants failed: {', '.join(m['failed'])}" if m["failed"] else "") + "):")
            lines.append(f"    {'process':<14} {'at 60 s':>8} {'at 600 s':>9} {'at end':>8} {'end at':>7} "
                         f"{'growth':>7}  lives (measured)")
            for name, p in m["processes"].items():
                lines.append(f"    {name:<14} {_cell(p['rss_60_s_mb'], 8)} {_cell(p['rss_600_s_mb'], 9)} "
                             f"{_cell(p['rss_end_mb'], 8)} {_cell(p['end_s'], 6)}s {_cell(p['growth_mb'], 7)}  "
                             f"{p['lives']} ({p['lives_measured']})"
                             + {True: "", False: "  <- over the limit", None: "  (no life measured)"}[p["ok"]])
            lines.append(f"    memory invariant: {'ok' if m['memory']['ok'] else 'FAIL'}: {m['memory']['detail']}")
        return "\n".join(lines)

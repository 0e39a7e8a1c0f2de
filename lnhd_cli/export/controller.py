"""The balance controller of ``lnhd simulate`` as C: ``lnhd_step(state, observation, command)``.

What "the controller" is here: everything between the walker's observation of a tick
and the hip shift the IK then moves the trunk by, as ``lnhd_cli`` computes it:

1. the observation channels (lnhd_cli/robot/channels.py): X, DX, Y, DY, phase and foot as
   observed, and the leaky integrals IX, IY, stepped by the tick's ``dt``;
2. every balance rule base on the channels it names, mirrored on steps on the right foot
   where its output says ``mirror: foot``; the outputs driving one plane add, a rule base
   where no rule fires gives 0 (``FuzzyController``);
3. what ``Walker.step`` does with that command (lnhd_cli/robot/walker.py): a command that is
   not finite is held at 0; each plane is bounded to +-``MAX_SHIFT`` scaled to the robot's
   sole (``shift_bounds``); the hip shift follows it through the first-order lag
   ``SHIFT_LAG``, each physics step of the tick moving it at most ``RATE_LIMIT`` (scaled
   likewise) times the step.

The gait, the IK and the ZMP measurement stay the robot's. The rate of the tick, the
physics step and the robot come from the scenario the rules were walked on.
"""

from __future__ import annotations

from lnhd_cli.export.cfile import CExport, header_text, source_text
from lnhd_cli.export.ctext import comment
from lnhd_cli.export.rules import DEFAULT_PREFIX, check_prefix, prepared, stems
from lnhd_cli.fuzzy.numbers import format_number
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.robot.channels import CHANNELS, INTEGRAL_TIME, PLANES, Wiring

# the channels the C reads, as C expressions of the observation and the state
CHANNEL_C = {"X": "observation->x", "DX": "observation->dx", "Y": "observation->y",
             "DY": "observation->dy", "phase": "observation->phase",
             "foot": "(real)observation->foot", "IX": "state->ix", "IY": "state->iy"}


def timing(scenario) -> dict:
    """The walker's numbers for a scenario: its tick, physics step, steps per tick, the lag's
    share per step (``Walker``: dt / SHIFT_LAG)."""
    from lnhd_cli.robot.walker import SHIFT_LAG

    dt = scenario.physics.timestep
    substeps = max(1, int(round(1.0 / (scenario.control_rate * dt))))
    return {"rate": scenario.control_rate, "dt": dt, "substeps": substeps, "follow": dt / SHIFT_LAG,
            "tick": substeps * dt, "lag": SHIFT_LAG}


def bounds(robot, dt: float) -> dict:
    """The bounds ``Walker`` puts on the hip shifts of ``robot``: each plane's bound (m) and
    largest move per physics step of ``dt`` s."""
    from lnhd_cli.robot.walker import RATE_LIMIT, shift_bounds

    scale = robot.scale
    rate = (RATE_LIMIT * scale[0], RATE_LIMIT * scale[1])
    return {"max_shift": shift_bounds(robot), "rate_limit": rate,
            "step": (rate[0] * dt, rate[1] * dt)}


def _check_channels(base: RuleBase) -> Wiring:
    wiring = Wiring.of(base)  # a located error if it cannot drive the biped
    for name in base.input_names:
        if name not in CHANNEL_C:
            raise base.error(f"input {name}: the channel {name} has no C form in lnhd export "
                             f"(it writes {', '.join(CHANNEL_C)})", ("inputs", name))
    return wiring


def export_controller(rule_bases: list[RuleBase], sources: list[str], robot, scenario, *,
                      prefix: str | None = None, precision: str = "double") -> CExport:
    """The controller of ``rule_bases`` (read from ``sources``) on ``robot`` (a
    :class:`~lnhd_cli.robot.biped.Robot`) at the rates of ``scenario``: PREFIX.c and PREFIX.h
    with ``PREFIX_step``, ``PREFIX_init`` and each rule base's ``PREFIX_STEM_eval``."""
    from lnhd_cli.errors import InputError

    if not rule_bases:
        raise InputError("the controller needs at least one balance rule base")
    check_prefix(prefix)
    prefix = prefix or DEFAULT_PREFIX
    wirings = [_check_channels(base) for base in rule_bases]
    names = [f"{prefix}_{stem}" for stem in stems(sources)]
    bases = prepared(rule_bases, sources, names, precision)
    real = bases[0].real
    numbers = {**timing(scenario), **bounds(robot, scenario.physics.timestep)}
    provenance = [f"for {robot.name} from"] + [b.source for b in bases]
    body = _declarations(prefix, real, numbers, robot) + "\n" + "\n".join(b.header() for b in bases)
    step = _step_source(prefix, real, numbers, bases, wirings)
    return CExport(prefix, header_text(prefix, provenance, body, real),
                   source_text(prefix, provenance, bases, real, step))


def _declarations(prefix: str, real, numbers: dict, robot) -> str:
    p, P, t = prefix, prefix.upper(), real.name
    (mx, my), (rx, ry) = numbers["max_shift"], numbers["rate_limit"]
    return f"""\
/* The balance controller of lnhd simulate for {comment(robot.name)}: call {p}_init once, then
 * {p}_step at every control tick, {P}_RATE_HZ times a second, with the tick's observation
 * (a real-time loop's fixed rate: the rules read DX, the change over one tick). */
#define {P}_RATE_HZ {numbers['rate']}
#define {P}_STEPS_PER_TICK {numbers['substeps']}  /* the lag's steps in a tick */
#define {P}_STEP_S ({format_number(numbers['dt'])})  /* s, one step of the lag */
#define {P}_MAX_SHIFT_X ({format_number(mx)})  /* m, the sagittal hip shift's bound */
#define {P}_MAX_SHIFT_Y ({format_number(my)})  /* m, the frontal hip shift's bound */
#define {P}_RATE_LIMIT_X ({format_number(rx)})  /* m/s, the fastest the sagittal shift moves */
#define {P}_RATE_LIMIT_Y ({format_number(ry)})  /* m/s, the fastest the frontal shift moves */

typedef struct {{
    {t} x;      /* sagittal ZMP error: the measured ZMP minus the planned one, m (forward +) */
    {t} dx;     /* x minus x at the previous tick, m (0 at the first) */
    {t} y;      /* frontal ZMP error, m (to the robot's left +) */
    {t} dy;     /* y minus y at the previous tick, m */
    {t} phase;  /* fraction of the current step: 0 where its double support begins, towards 1
                   at the next step's; -1 while the robot stands */
    int foot;{' ' * (len(t) - 2)}  /* the current step's support foot: 1 left, -1 right, 0 standing */
    {t} dt;     /* s since the previous tick (0 at the first): the integrals' step */
}} {p}_observation;
/* Where the ZMP is not measured (too little force under the feet) pass the last x and y
   and dx = dy = 0, as lnhd's walker does. */

typedef struct {{
    {t} ix, iy;            /* leaky integrals of x and y, m s (time constant {format_number(INTEGRAL_TIME)} s) */
    {t} shift_x, shift_y;  /* the hip shifts reached so far, m */
}} {p}_state;

typedef struct {{
    {t} swing, sway;       /* what the rules ask: the sum of the rule bases driving each
                              plane, m (0 where none fires) */
    {t} shift_x, shift_y;  /* the hip shifts to apply now, m: swing and sway bounded to
                              +-{P}_MAX_SHIFT_X/Y, followed through the lag of
                              {format_number(numbers['lag'])} s and the rate limit, {P}_STEPS_PER_TICK steps a tick */
}} {p}_command;

void {p}_init({p}_state *state);
void {p}_step({p}_state *state, const {p}_observation *observation, {p}_command *command);
"""


def _step_source(prefix: str, real, numbers: dict, bases, wirings) -> str:
    lit = lambda v: real.literal(real.value(v))  # noqa: E731
    channels = [CHANNEL_C.get(name, "0") for name in CHANNELS]
    lines = [f"void {prefix}_init({prefix}_state *state)\n{{",
             "    state->ix = state->iy = state->shift_x = state->shift_y = 0;\n}\n",
             f"void {prefix}_step({prefix}_state *state, const {prefix}_observation *observation,",
             f"{' ' * (len(prefix) + 10)}{prefix}_command *command)\n{{",
             f"    real channel[{len(channels)}], shift[2] = {{0, 0}}, value, move;",
             "    real target_x, target_y;", "    int k;",
             "    /* the leaky integrals, one step of dt per tick */",
             f"    state->ix += observation->dt * (observation->x - state->ix / {lit(INTEGRAL_TIME)});",
             f"    state->iy += observation->dt * (observation->y - state->iy / {lit(INTEGRAL_TIME)});"]
    lines += [f"    channel[{k}] = {expression};  /* {name} */"
              for k, (name, expression) in enumerate(zip(CHANNELS, channels))]
    for base, wiring in zip(bases, wirings):
        lines += _part(base, wiring)
    lines += _follow(prefix, real, numbers)
    return "\n".join(lines) + "\n}\n"


def _part(base, wiring: Wiring) -> list[str]:
    """One rule base's share: its channels (reflected on a right-foot step if it mirrors),
    its output added to its plane's where a rule fired."""
    plane = wiring.plane
    plain = ", ".join(f"channel[{c}]" for c in wiring.channels)
    lines = [f"    /* {comment(base.rule_base.name)}: {PLANES[plane]} */"]
    if wiring.mirrored:
        reflected = ", ".join(f"{'-' if r < 0 else ''}channel[{c}]"
                              for c, r in zip(wiring.channels, wiring.reflect))
        lines += [f"    if (channel[{wiring.side}] < 0) {{  /* a step on the right foot: reflected */",
                  f"        value = {base.symbol}_eval({reflected});",
                  "        if (value == value)",
                  f"            shift[{plane}] += -value;",
                  "    } else {", f"        value = {base.symbol}_eval({plain});",
                  "        if (value == value)", f"            shift[{plane}] += value;", "    }"]
    else:
        lines += [f"    value = {base.symbol}_eval({plain});", "    if (value == value)",
                  f"        shift[{plane}] += value;"]
    return lines


def _follow(prefix: str, real, numbers: dict) -> list[str]:
    """Walker.step: bounded, then the lag and the rate limit, one physics step at a time."""
    lit = lambda v: real.literal(real.value(v))  # noqa: E731
    (mx, my), (sx, sy) = numbers["max_shift"], numbers["step"]
    lines = ["    command->swing = shift[0];", "    command->sway = shift[1];",
             "    /* the walker: a command that is not finite is held at 0, then bounded */"]
    for axis, value, bound in (("x", "shift[0]", mx), ("y", "shift[1]", my)):
        lines += [f"    target_{axis} = {value} - {value} == 0 ? {value} : 0;",
                  f"    target_{axis} = target_{axis} < {lit(-bound)} ? {lit(-bound)} : "
                  f"(target_{axis} > {lit(bound)} ? {lit(bound)} : target_{axis});"]
    lines.append(f"    for (k = 0; k < {numbers['substeps']}; k++) {{  /* the lag and the rate limit */")
    for axis, step in (("x", sx), ("y", sy)):
        lines += [f"        move = (target_{axis} - state->shift_{axis}) * {lit(numbers['follow'])};",
                  f"        move = move < {lit(step)} ? move : {lit(step)};",
                  f"        state->shift_{axis} += move > {lit(-step)} ? move : {lit(-step)};"]
    lines += ["    }", "    command->shift_x = state->shift_x;", "    command->shift_y = state->shift_y;"]
    return lines

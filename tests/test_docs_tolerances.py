"""The tolerances and sizes of tests that the pages quote are the tests' own: each claim below is
written with the names of a module's constants, the page holds it with their values, and the
functions it names use those constants. A tolerance changed in a test, or on a page, fails here."""

from __future__ import annotations

import importlib
import inspect
import math
import re
import string
from typing import Any, ClassVar, NamedTuple

import pytest
from docs_pages import cardinal, page


class Quote(NamedTuple):
    """A page's claim about constants of ``module`` (``{NAME:spec}`` fields), and the functions of
    ``module`` that use them (each constant in at least one)."""

    page: str
    claim: str
    module: str
    users: tuple[str, ...]


def _scientific(value: float) -> str:
    """``5e-2``, ``1e-12``: as the pages write a small number in prose."""
    return re.sub(r"e([+-])0*(\d)", r"e\1\2", f"{value:.0e}").replace("e+", "e")


def _bits(step: float) -> str:
    """``16-bit``: an encoder of ``step`` [rad] over a turn."""
    bits = round(math.log2(2.0 * math.pi / step))
    assert math.isclose(step, 2.0 * math.pi / 2**bits), f"{step:g} rad is not a turn over a power of two"
    return f"{bits}-bit"


def _power(value: float) -> str:
    """``$10^{-12}$``: a power of ten in the pages' math."""
    exponent = round(math.log10(value))
    assert math.isclose(value, 10.0**exponent), f"{value:g} is not a power of ten"
    return f"$10^{{{exponent}}}$"


class _Claim(string.Formatter):
    """Formats a claim from a module's constants, with the specs the pages need besides format's."""

    SPECS: ClassVar[dict[str, Any]] = {
        "sci": _scientific,
        "tex": _power,
        "n": lambda x: f"{x:,}".replace(",", " "),  # 10 000
        "pct": lambda x: f"{100 * x:g} %",
        "kHz": lambda period: f"{1e-3 / period:g} kHz",
        "ms": lambda seconds: f"{1e3 * seconds:g} ms",
        "word": lambda x: {2: "twice", 3: "three times", 5: "five times", 10: "ten times"}[int(x)],
        "cardinal": cardinal,  # four
        "count": lambda items: cardinal(len(items)),  # the length of a tuple, in words
        "bits": _bits,
    }

    def format_field(self, value: Any, format_spec: str) -> str:
        show = self.SPECS.get(format_spec)
        return show(value) if show else format(value, format_spec)


QUOTES = [
    Quote(
        "deploy.md",
        "agree with Pinocchio within {TOLERANCE:sci} relative on random states",
        "test_codegen",
        ("test_every_arm_matches_pinocchio",),
    ),
    Quote(
        "deploy.md",
        "ABA's accelerations themselves within {TOLERANCE:sci} on {ISSUE_STATES:n} states",
        "test_codegen",
        ("test_issue_arms_match_pinocchio_accelerations",),
    ),
    Quote(
        "deploy.md",
        "`afsmc_control` agrees with `Controller.step` within {TOLERANCE:sci} relative over "
        "{STATES:n} random states",
        "test_export",
        ("test_step_agrees_with_the_python_step", "step_difference"),
    ),
    Quote(
        "deploy.md",
        "blocks of states from {SPREADS[0]:sci} rad to {SPREADS[4]:sci} rad off the motion",
        "test_export",
        ("step_difference",),
    ),
    Quote(
        "deploy.md",
        "(`tau` differs by the RNEA's last bits only, within the {TOLERANCE:sci} above)",
        "test_export",
        ("test_step_agrees_with_the_python_step",),
    ),
    Quote(
        "deploy.md",
        "(`run_scenario(controller_library=...)`, {RUN_DURATION:g} s at {CONTROL_DT:kHz}) "
        "reproduces the Python run's metrics within {RUN_TOLERANCE:sci} relative",
        "test_export",
        ("test_closed_loop_through_the_library_reproduces_the_python_run",),
    ),
    Quote(
        "deploy.md",
        "The {RUN_TOLERANCE:sci} agreement is tested on the ideal loop over {RUN_DURATION:g} s",
        "test_export",
        ("test_closed_loop_through_the_library_reproduces_the_python_run",),
    ),
    Quote(
        "deploy.md",
        "carry a last bit further than {RUN_TOLERANCE:sci} by themselves",
        "test_export",
        ("test_a_whole_run_departs_no_further_than_a_last_bit_change_in_python",),
    ),
    Quote(
        "deploy.md",
        "the library may depart from Python at most {LAST_BIT_FACTOR:word} as far as Python departs from "
        "itself with u_eq raised by one ulp",
        "test_export",
        ("test_a_whole_run_departs_no_further_than_a_last_bit_change_in_python",),
    ),
    Quote(
        "deploy.md",
        "Matching them within {RUN_TOLERANCE:sci} would need",
        "test_export",
        ("test_a_whole_run_departs_no_further_than_a_last_bit_change_in_python",),
    ),
    Quote(
        "simulation.md",
        "the terms agree within {TERMS_AGREEMENT:tex}, the closed-loop trajectories within "
        "{TRAJECTORY_AGREEMENT:tex} rad and free motion over 1 s within {FREE_MOTION_AGREEMENT:tex} rad: "
        "`tests/test_mujoco_plant.py` holds them",
        "test_mujoco_plant",
        (
            "test_mass_matrix_and_bias_forces_agree",
            "test_tracking_trajectories_agree_at_the_same_step",
            "test_free_motion_agrees_without_a_controller",
        ),
    ),
    Quote(
        "byo_robot.md",
        "Its mass matrix and RNEA equal `robot.perturbed(mismatch)`'s to {AGREEMENT:sci}",
        "test_urdf_io",
        (
            "test_written_plant_has_the_perturbed_mass_matrix",
            "test_written_plant_has_the_perturbed_inverse_dynamics",
        ),
    ),
    Quote(
        "fuzzy.md",
        "its outputs equal the compiled grid's to {GRID_AGREEMENT:sci}, which the tests check",
        "test_fuzzy_mamdani",
        ("test_general_engine_equals_the_compiled_grid",),
    ),
    Quote(
        "fuzzy.md",
        "Against a {DENSE_SAMPLES:d}-point reference, afsmc's centroid errs at least "
        "{CLOSER_THAN_SAMPLING:d} times less than scikit-fuzzy's",
        "test_fuzzy_reference",
        ("test_exact_centroid_is_closer_to_the_truth_than_sampling", "dense_reference"),
    ),
    Quote(
        "fuzzy.md",
        "jumps inside the universe against a {JUMP_SAMPLES:d}-point reference",
        "test_fuzzy_reference",
        ("test_vertical_edges_inside_the_universe_are_exact",),
    ),
    Quote(
        "fuzzy.md",
        "Center-average against a direct sum over all rules, to {DIRECT_SUM_AGREEMENT:sci} of "
        "the output range",
        "test_fuzzy_reference",
        ("test_center_average_matches_a_direct_sum_over_rules",),
    ),
    Quote(
        "fuzzy.md",
        "the output set on {SAMPLES:d} samples): Mamdani within {MAMDANI_AGREEMENT:sci} of the "
        "output range, Sugeno within {SUGENO_AGREEMENT:sci} relative",
        "test_fis_layouts",
        ("reference", "_assert_like_reference"),
    ),
    Quote(
        "fuzzy.md",
        "checked against hand-derived values and an independent {SAMPLES:d}-sample evaluation",
        "test_fis_layouts",
        ("reference",),
    ),
    Quote(
        "decisions.md",
        "the hold weights give the layer term on a 5 ms grid within {HOLD_AGREEMENT:tex} of "
        "the exact convolution's largest value (`tests/test_bound_terms.py`)",
        "test_bound_terms",
        ("test_the_layer_filter_is_the_convolution_integral_on_a_grid_five_times_coarser",),
    ),
    Quote(
        "decisions.md",
        "prediction with simulated plants of the set (within {PREDICTION_AGREEMENT:pct})",
        "test_bound_terms",
        ("test_the_loop_with_the_state_in_it_predicts_a_plant_of_the_set_and_without_it_does_not",),
    ),
    Quote(
        "decisions.md",
        "late $\\max|e|$ within {PREDICTION_AGREEMENT:pct} at three corners of the planar arm's realistic "
        "loop, where the loop without it is more than {PREDICTION_AGREEMENT:pct} off",
        "test_bound_terms",
        ("test_the_loop_with_the_state_in_it_predicts_a_plant_of_the_set_and_without_it_does_not",),
    ),
    Quote(
        "decisions.md",
        "with $T$ it stays within it up to {STATE_SPREADS[2][0]:g} rad and {STATE_SPREADS[2][1]:g} rad/s off "
        "the motion",
        "test_bound_terms",
        ("test_the_state_slopes_leave_a_rest_within_their_taylor_allowance_and_a_flipped_sign_would_not",),
    ),
    Quote(
        "decisions.md",
        "satisfies $B_0 + R(B) = B$ to {FIXED_POINT_AGREEMENT:tex}",
        "test_bound_terms",
        ("test_every_bound_the_certificate_solves_for_is_a_fixed_point_of_the_map_it_solves",),
    ),
    Quote(
        "decisions.md",
        "the same operations as `LoopStep.advance`, agreeing to {KERNEL_AGREEMENT:tex}",
        "test_loop_kernel",
        ("test_the_compiled_loop_is_the_python_step_at_every_period",),
    ),
    Quote(
        "decisions.md",
        "over 12 s (ended at the start's posture); tapered, the two agree to {END_AGREEMENT:pct}",
        "test_spectrum",
        ("test_a_runs_share_does_not_hang_on_where_the_run_ends",),
    ),
    Quote(
        "decisions.md",
        "leaks less than {LEAK:tex} of its power above the cutoff (`tests/test_spectrum.py`, where the raw "
        "run's share of the same motion is above {RAW_LEAK:tex})",
        "test_spectrum",
        ("test_slow_motion_leaks_nothing_above_the_cutoff",),
    ),
    Quote(
        "decisions.md",
        "twice as many cycles give the 12 s tracking run's shares within {END_AGREEMENT:pct} of ten's",
        "test_spectrum",
        ("test_ramps_of_half_and_twice_the_cycles_give_the_same_shares",),
    ),
    Quote(
        "decisions.md",
        "within about {ROUNDING:tex} relative over {LONG_RUN:n} steps; the tests",
        "test_sums",
        ("test_over_a_long_run_the_sums_differ_from_numpys_by_rounding",),
    ),
    Quote(
        "decisions.md",
        "the tests check {AGREEMENT:tex})",
        "test_sums",
        (
            "test_compute_metrics_agrees_with_the_reference_functions",
            "test_without_numba_compute_metrics_gives_the_same_indices",
        ),
    ),
    Quote(
        "leaderboard.md",
        "the settled errors of the smooth laws are those of {FINE_STEP:ms} steps within {STEP_AGREEMENT:pct} "
        "(`tests/test_leaderboard.py`)",
        "test_leaderboard",
        ("test_the_boards_physics_step_gives_the_settled_errors_of_a_tenth_of_a_millisecond",),
    ),
    Quote(
        "viewer.md",
        "every frame of an exported run must lie inside {FRAME_SHARE:pct} of the frame",
        "test_visualization_browser_framing",
        ("test_the_whole_robot_and_its_path_are_inside_the_frame", "test_the_live_server_frames_the_ur5_run"),
    ),
    Quote(
        "decisions.md",
        "a whole multiple of `dt` (checked to a relative {MULTIPLE_TOLERANCE:tex})",
        "afsmc.core.validation",
        ("steps_per_period",),
    ),
    Quote(
        "performance.md",
        "and agrees with the reference within {TOLERANCE:sci};",
        "test_native_loop",
        ("assert_close",),
    ),
    Quote(
        "performance.md",
        "each controller's kernel update equals `Controller.step` bit for bit at {STATES:d} random states",
        "test_control_kernels",
        ("test_the_kernel_gives_the_bits_of_each_controller_step",),
    ),
    Quote(
        "performance.md",
        "every controller of `CONTROLLER_BUILDERS`, both scenarios ({DURATION:g} s), planar, ur5 and panda",
        "test_fast_loop",
        ("test_every_controller_gives_the_reference_results",),
    ),
    Quote(
        "performance.md",
        "the same with noise, an encoder, a {LATE:cardinal}-sample delay, a filtered-difference velocity, "
        "{CONTROL_DT:kHz} control and lagging, noisy, saturated actuators",
        "test_fast_loop",
        ("test_a_realistic_board_and_actuators_give_the_reference_results",),
    ),
    Quote(
        "performance.md",
        "the realistic loop ({CONTROL_DT:kHz}, noisy {REALISTIC.quantization:bits} encoder, "
        "{REALISTIC.delay:cardinal}-sample delay, velocity {REALISTIC.velocity}) for every controller",
        "test_fast_loop",
        ("test_the_realistic_loop_stays_on_the_fast_engine",),
    ),
    Quote(
        "performance.md",
        "rk4 on the ideal loop and with an observer {LATE:cardinal} samples late on panda",
        "test_fast_loop",
        ("test_rk4_gives_the_reference_results",),
    ),
    Quote(
        "performance.md",
        "the generated RNEA and ABA agree with Pinocchio's within {TOLERANCE:sci} relative on random states "
        "on every arm of `afsmc robots` ({ISSUE_STATES:n} states on planar, ur5 and panda)",
        "test_codegen",
        ("test_every_arm_matches_pinocchio", "test_issue_arms_match_pinocchio_accelerations"),
    ),
    Quote(
        "performance.md",
        "a lockstep batch of {BATCH:count} controllers on plants of sampled payloads: every metric within "
        "{TOLERANCE:sci} relative of the reference run's, every array within {TOLERANCE:sci} of its largest "
        "value",
        "test_native_loop",
        ("test_a_lockstep_batch_on_the_generated_model_agrees_with_the_reference", "assert_close"),
    ),
    Quote(
        "performance.md",
        "campaign rows in lockstep agree with the reference rows within {TOLERANCE:sci} relative",
        "test_campaign_lockstep",
        ("assert_same_rows",),
    ),
    Quote(
        "performance.md",
        "departs from its own run by more than {TOLERANCE:sci} within {DURATION:g} s "
        "(`tests/test_native_loop.py` checks it)",
        "test_native_loop",
        ("test_a_saturated_chattering_run_magnifies_one_rounding_beyond_the_tolerance",),
    ),
    Quote(
        "performance.md",
        "**Where {TOLERANCE:sci} cannot hold.** A run whose torque saturates while it chatters",
        "test_native_loop",
        ("test_a_saturated_chattering_run_magnifies_one_rounding_beyond_the_tolerance",),
    ),
    Quote(
        "performance.md",
        '(the effect "Where {TOLERANCE:sci} cannot hold" describes, which `tests/test_native_loop.py` '
        "measures",
        "test_native_loop",
        ("test_a_saturated_chattering_run_magnifies_one_rounding_beyond_the_tolerance",),
    ),
    Quote(
        "performance.md",
        "the bit can agree to {TOLERANCE:sci} on such a run",
        "test_native_loop",
        ("test_a_saturated_chattering_run_magnifies_one_rounding_beyond_the_tolerance",),
    ),
    Quote(
        "performance.md",
        "and accepts {TOLERANCE:sci} (the issue's tolerance) instead",
        "test_native_loop",
        ("assert_close",),
    ),
]


def _constants(claim: str) -> set[str]:
    """The names of the constants a claim's fields read (``SPREADS[0]`` reads ``SPREADS``)."""
    fields = [field for _, field, _, _ in string.Formatter().parse(claim) if field]
    return {re.sub(r"\W.*", "", field) for field in fields}


def _name(quote: Quote) -> str:
    return f"{quote.page}:{quote.module}:{'/'.join(sorted(_constants(quote.claim)))}"


@pytest.mark.parametrize("quote", QUOTES, ids=_name)
def test_a_quoted_tolerance_is_the_one_its_test_holds(quote: Quote) -> None:
    """The page quotes the constants' values where the claim says, and the named functions use them."""
    module = importlib.import_module(quote.module)
    claim = _Claim().vformat(quote.claim, (), vars(module))
    assert claim in page(quote.page), f"{quote.page} does not say: {claim}"
    sources = " ".join(inspect.getsource(getattr(module, name)) for name in quote.users)
    unused = [name for name in _constants(quote.claim) if not re.search(rf"\b{name}\b", sources)]
    assert not unused, f"{', '.join(quote.users)} of {quote.module} do not use {unused}"

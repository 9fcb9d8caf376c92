#!/usr/bin/env bash
# Mutation run (mutmut) over the numerical core, the check and the provisions, each with a
# fast test subset. Not part of CI or of the normal test run.
#
#   benchmarks/mutation.sh [PROFILE] [MUTANT-GLOB ...]
#
# PROFILE (default quick):
#   quick   DAF/DLC/lift-off post-processing (core/amplification.py) and the check
#           (compare.py) against the tests that pin numbers, verdicts and edges (~1 h on
#           one core of a loaded machine)
#   core    everything in vbicheck/core/ against the deterministic independent crossings,
#           the closed forms, the core-model, integrator and pinning tests, three invariants
#           and tests/test_mutation_{core,settings,propagation,coupled,crossing,vehicle,
#           surface}.py (the 23 s harmonic-roughness independent cases
#           and the crawl invariant are left to `all` for speed; a survivor costs ~20 s).
#           Too slow for one sitting: restrict it, e.g. 'vbicheck.core.bridge.simple.*'
#   bridge  core/bridge/effects.py (named effects, influence lines, static maxima, loaded
#           parts) and core/bridge/continuous.py (the finite-element continuous beam)
#           against the `core` subset plus a fast selection of the continuous-beam tests
#           (tests/test_continuous.py, test_continuous_dynamics.py, test_continuous_case.py
#           without their three slowest tests, ~7 s of 16 s: the three-span exact
#           frequencies, the effect convergence in modes and elements and the sweep),
#           tests/test_linalg_statics.py, tests/test_loaded_parts.py and
#           tests/test_mutation_bridge.py (~45 s in all on a loaded machine: a survivor of
#           effects.py, which every test uses, costs that; ~1100 mutants each file)
#   check   compare.py and the provisions package against the verdict and provision tests
#           and tests/test_mutation_{provisions,compare}.py (~35 min)
#   all     the [tool.mutmut] section of pyproject.toml as it stands (many hours)
#   measured  the measured-profile and truck parts of the core (core/profile.py, iri.py,
#           trucks.py, linalg.py, model.py, montecarlo.py) against the profile, IRI, truck,
#           linear-algebra, core-model and loaded-part tests and
#           tests/test_mutation_measured.py, tests/test_mutation_montecarlo.py (~40 s per full
#           subset run before the Monte Carlo file, which adds ~13 s;
#           the docs test of the library is left out: docs/ is not copied). Restrict it by
#           file, e.g. 'vbicheck.core.profile.*'
# MUTANT-GLOB restricts the run to matching mutant names, e.g. 'vbicheck.compare*' or
# 'vbicheck.core.bridge.x_*' (the functions of core/bridge/__init__.py). mutmut numbers a
# function's mutants anew when the covered lines change: compare survivors of two runs by
# their diff (`python -m mutmut show NAME`), not by their number. Results and the
# explained survivors: docs/validation.md, "Mutation testing".
#
# It works in a scratch copy of the committed files (HEAD) (MUTATION_DIR, default a new temporary
# folder, kept for `python -m mutmut show NAME` there), on one child process and one BLAS
# thread (MUTATION_CHILDREN, default 1), and prints every mutant's status and a summary.
# Do not edit this script while it runs: bash reads it as it goes, and an edit above the
# running line can start `mutmut run` a second time (run a copy if you must edit; a copy
# outside benchmarks/ needs MUTATION_ROOT=/path/to/checkout, the tree whose HEAD it copies).
set -euo pipefail
root=${MUTATION_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
python=${PYTHON:-python}
profile=${1:-quick}
[ $# -gt 0 ] && shift
work=${MUTATION_DIR:-$(mktemp -d -t vbicheck-mutation.XXXXXX)}
children=${MUTATION_CHILDREN:-1}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 PYTHONHASHSEED=0

pin="tests/test_pinning.py::test_example2_poor_lifts_off_at_every_speed_and_the_minimum_is_the_on_span_one"
pin="$pin tests/test_pinning.py::test_dlc_is_the_maximum_while_the_axle_is_on_the_span"
pin="$pin tests/test_pinning.py::test_a_smooth_surface_never_lifts_off"
pin="$pin tests/test_pinning.py::test_every_reported_maximum_is_the_maximum_of_its_history"
pin="$pin tests/test_pinning.py::test_peak_refinement_stops_at_the_ends_masks_and_jumps"
inv="tests/test_invariants.py::test_sigma_scales_with_sqrt_of_the_roughness_coefficient"
inv="$inv tests/test_invariants.py::test_smooth_surface_has_no_random_part"
inv="$inv tests/test_invariants.py::test_peak_factor_reaches_the_result_only_through_post_processing"
inv_fast=$inv
inv="$inv tests/test_invariants.py::test_crawl_speed_gives_daf_one"
# the independent integration of the coupled equations: the deterministic crossings (3 s);
# the harmonic-roughness cases (23 s) run in `all`, not in `core`, for speed
indep="tests/validation/test_independent_coupled.py::test_deterministic_crossing_against_an_independent_integration"
core_tests="$indep tests/validation/test_closed_forms.py tests/test_core_models.py
            tests/test_integrator.py tests/test_mutation_core.py tests/test_mutation_settings.py
            tests/test_mutation_propagation.py tests/test_mutation_coupled.py
            tests/test_mutation_crossing.py tests/test_mutation_vehicle.py
            tests/test_mutation_surface.py $pin $inv_fast"
# the continuous-beam tests but the three slowest (8 s of 16 s; they stay in `all`)
cont="tests/test_continuous.py::test_two_equal_spans_first_two_frequencies"
cont="$cont tests/test_continuous.py::test_stiffness_and_mass_per_span_against_the_exact_solution"
cont="$cont tests/test_continuous.py::test_mesh_convergence_of_frequencies_shapes_and_curvatures"
cont="$cont tests/test_continuous.py::test_two_span_hogging_influence_line_three_moment_equation"
cont="$cont tests/test_continuous.py::test_unequal_spans_three_moment_and_statics"
cont="$cont tests/test_continuous.py::test_modal_flexibility_converges_to_the_exact_influence_line"
cont="$cont tests/test_continuous.py::test_default_effects_and_names"
cont="$cont tests/test_continuous.py::test_one_span_continuous_model_is_the_simple_beam"
cont="$cont tests/test_continuous_dynamics.py::test_direct_beam_sign_convention_static"
cont="$cont tests/test_continuous_dynamics.py::test_moving_force_on_two_spans_against_direct_newmark_integration"
cont="$cont tests/test_continuous_dynamics.py::test_one_span_finite_element_model_is_the_closed_form"
cont="$cont tests/test_continuous_dynamics.py::test_a_continuous_bridge_where_the_hogging_moment_governs"
cont="$cont tests/test_continuous_case.py::test_one_span_list_is_the_simply_supported_case"
cont="$cont tests/test_continuous_case.py::test_continuous_case_with_values_per_span_and_sections"
cont="$cont tests/test_continuous_case.py::test_bad_continuous_input_names_the_field"
cont="$cont tests/test_continuous_case.py::test_info_lists_supports_and_effects"
cont="$cont tests/test_continuous_case.py::test_the_hogging_moment_governs_a_provision_end_to_end"
cont="$cont tests/test_linalg_statics.py tests/test_loaded_parts.py tests/test_mutation_bridge.py"
check_tests="tests/test_verdict_edges.py tests/test_compare.py tests/test_provisions.py
             tests/test_provisions_bounds.py tests/test_provisions_effects.py
             tests/test_provisions_loading.py tests/test_provisions_messages_slips.py
             tests/test_verdict_cli.py tests/test_mutation_provisions.py
             tests/test_mutation_compare.py"
case $profile in
  quick) mutate="vbicheck/core/amplification.py vbicheck/compare.py"
         tests="$check_tests $pin $inv tests/validation/test_closed_forms.py tests/test_mutation_amplification.py" ;;
  core)  mutate="vbicheck/core/*"; tests="$core_tests" ;;
  bridge) mutate="vbicheck/core/bridge/effects.py vbicheck/core/bridge/continuous.py"
         tests="$core_tests $cont" ;;
  check) mutate="vbicheck/compare.py vbicheck/provisions/*"; tests="$check_tests" ;;
  all)   mutate=""; tests="" ;;
  measured)
         mutate="vbicheck/core/profile.py vbicheck/core/iri.py vbicheck/core/trucks.py
                 vbicheck/core/linalg.py vbicheck/core/model.py vbicheck/core/montecarlo.py"
         tests="tests/test_profile_iri.py tests/test_profile_spectrum.py tests/test_profile_case.py
                tests/test_vehicles_core.py tests/test_vehicles_dynamics.py
                tests/test_vehicles_cases.py tests/test_vehicles_library.py
                tests/test_linalg_statics.py tests/test_core_models.py
                tests/test_loaded_parts.py tests/test_mutation_measured.py
                tests/test_mutation_montecarlo.py
                --deselect tests/test_vehicles_library.py::test_the_docs_say_which_truck_sizes_the_library_lacks" ;;
  *) echo "error: profile '$profile' is not one of quick, core, bridge, check, all, measured" >&2; exit 2 ;;
esac

"$python" -c "import mutmut" 2>/dev/null || {
  echo "error: mutmut is not installed; pip install 'mutmut>=3.3,<4'" >&2; exit 2; }
mkdir -p "$work"
# the committed state (HEAD), not the working tree
(cd "$root" && git archive --format=tar HEAD) | tar -xf - -C "$work"
cd "$work"
if [ -n "$mutate" ]; then
  # the profile's files and tests replace those of [tool.mutmut] in the scratch copy
  MUTATE="$mutate" TESTS="$tests" "$python" - <<'PY'
import os, re
text = open("pyproject.toml", encoding="utf-8").read()
def arr(words):
    return "[" + ", ".join(f'"{w}"' for w in words.split()) + "]"
text = re.sub(r"only_mutate = \[[^\]]*\]", "only_mutate = " + arr(os.environ["MUTATE"]), text)
text = re.sub(r"pytest_add_cli_args_test_selection = \[[^\]]*\]",
              "pytest_add_cli_args_test_selection = " + arr(os.environ["TESTS"]), text)
open("pyproject.toml", "w", encoding="utf-8").write(text)
PY
fi
echo "mutation run ($profile) in $work, $children child process(es)"
set +e
"$python" -m mutmut run --max-children "$children" "$@"
status=$?
set -e
"$python" -m mutmut results --all true > results.txt 2>&1 || true
grep -v ": not checked$" results.txt || true
"$python" - <<'PY'
import collections, re
counts = collections.Counter()
for line in open("results.txt", encoding="utf-8"):
    m = re.match(r"\s*(\S+__mutmut_\d+): (.+)$", line)
    if m:
        counts[m.group(2).strip()] += 1
print("summary: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
      + f"; total {sum(counts.values())}")
PY
exit $status

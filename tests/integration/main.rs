//! The integration tests, one binary: a module a reference problem (its header names the
//! source, the goal, the case, the expected numbers and the tolerances), the shared case
//! builders and harnesses in `tests/common`. One binary links the library once and runs
//! every test in one process (`cargo test --test integration NAME` runs the tests whose
//! path contains NAME, e.g. `axial_rod::` for one file).
//!
//! A new test file can start as `tests/NAME.rs` (cargo builds it as a binary of its own,
//! with `mod common;`) and move here as a module.

#[path = "../common/mod.rs"]
mod common;

mod added_mass_annulus;
mod axial_rod;
mod bad_input;
mod bad_units;
mod bit_lateral_excitation;
mod bit_loads;
mod broomstick_fit_edge;
mod buckled_vertical_string;
mod buckled_without_straight_equilibrium;
mod cantilever_beam;
mod check_summary;
mod compression_against_the_wall;
mod continuity_in_the_loads;
mod critical_speeds_at_a_veering;
mod critical_wob_horizontal;
mod critical_wob_vertical;
mod divergence_window_inside_interval;
mod element_matrices;
mod endurance_limit;
mod fatigue_input_and_outputs;
mod fatigue_lubinski_dogleg_limit;
mod fatigue_lubinski_fe;
mod fatigue_miner;
mod field_inputs;
mod field_units_paper_s_well;
mod field_units_round_trip;
mod figure_units;
mod fluid_swirl;
mod friction_force_output;
mod friswell_two_disk_rotor;
mod full_gauge_bit_clearance;
mod greenhill_torque;
mod grid_independent_critical_speeds;
mod grid_independent_onset;
mod hanging_string_in_mud;
mod heavy_column_reference;
mod helical_buckling_horizontal;
mod helix_friction_horizontal;
mod inclined_hole_soft_string;
mod jeffcott_unbalance_response;
mod lock_up_summary;
mod map_failed_point;
mod minimum_curvature;
mod mode_tracking_crossing;
mod newton_round_off_floor;
mod off_bottom_bit_drag;
mod onset_through_zero_frequency;
mod operating_map;
mod output_units;
mod output_units_every_file;
mod paper_cases_end_to_end;
mod paper_cases_static;
mod paper_s_well_verdict;
mod penetration_warning;
mod pinned_column_under_compression;
mod pinned_tube_harmonic_force;
mod positions_on_the_string;
mod reduced_response_convergence;
mod report_html;
mod report_sections;
mod reproducibility;
mod resonance_margin;
mod response_input;
mod response_outputs;
mod rigid_rotor_on_springs;
mod robustness;
mod rod_kinds_in_basis;
mod rotating_fluid_instability;
mod rotating_while_tripping;
mod rotor_parts_input;
mod simulate_bad_input;
mod simulate_energy;
mod simulate_fluid_whirl_growth;
mod simulate_rubbing_rotor;
mod simulate_step_convergence;
mod simulate_unbalance_orbit;
mod slack_off_horizontal_well;
mod slack_string_eigensolver;
mod soft_string_build_capstan;
mod soft_string_johancsik_discrete;
mod soft_string_shoe_mid_element;
mod speed_dependent_loads;
mod spinning_shaft_whirl;
mod stabilizer_blade_stiffness;
mod static_failure;
mod stick_slip_aarsnes_shor;
mod stick_slip_bad_input;
mod stick_slip_limits;
mod stick_slip_rgd;
mod sub_grid_instability;
mod td_bad_input;
mod td_command_straight_hole;
mod td_straight_inclined_hole;
mod torsional_rod;
mod torsional_rod_end_torque;
mod unstable_range_bookkeeping;
mod warning_units;

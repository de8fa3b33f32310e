// Simulation-only sources, relative to rtl/: behavioural models of the vendor primitives that
// the design instantiates (the inter-chip link's ECP5 DDR I/O). Read by the Verilator lint and
// co-simulation (crates/rtl-cosim verilator.rs) after rtl/proof.f; never by the synthesis
// (rtl/synth/run.sh reads rtl/proof.f only: Yosys maps the primitives to the pins' I/O logic).
sim/proof_ecp5_ddr_sim.sv

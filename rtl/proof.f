// The design's sources in elaboration order, one a line, relative to rtl/: the one file list that
// every flow reads (the Verilator lint and co-simulation, crates/rtl-cosim verilator.rs; the
// synthesis, rtl/synth/run.sh). Include files (proof_*.vh) are found through +incdir / -I rtl.
proof_leading_one.sv
proof_table.sv
proof_rsqrt.sv
proof_recip.sv
proof_exponent.sv
proof_dot.sv
proof_shadow_counter.sv
proof_processor.sv
proof_delay.sv
proof_table_pipe.sv
proof_normalize_pipe.sv
proof_exponent_pipe.sv
proof_pipelined_processor.sv
proof_decoder.sv
proof_pipeline.sv
proof_segment.sv
proof_link_tx.sv
proof_link_rx.sv
proof_linked_pipeline.sv

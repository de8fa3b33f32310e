// proof_segment: a run of fully pipelined processors, First .. First + Count - 1 of a pipeline,
// chained as proof_pipeline.sv chains them with Pipelined = 1 (every processor ready: no ready
// network): one chip's share of a pipeline split over chips (proof_linked_pipeline.sv, and the
// synthesis wrapper's linked chip, rtl/synth/proof_synth_top.sv Unit = 3). Its last processor's
// whole bus comes out (the next chip's input through the link, or the end of the stage). tap_*
// are its processors' output transfers of surfaces, as proof_pipeline.sv's.
module proof_segment #(
  parameter integer First     = 0,
  parameter integer Count     = 1,
  parameter integer Normalize = 0,
  `include "proof_profile.vh"
) (
  input  logic                    clk_i,
  input  logic                    rst_ni,
  input  logic                    in_valid_i,
  input  logic [BusBits-1:0]      in_bus_i,
  output logic                    out_valid_o,
  output logic [BusBits-1:0]      out_bus_o,
  output logic [Count-1:0]        tap_valid_o,
  output logic [Count*3*IntW-1:0] tap_intensity_o
);
  logic               valid [0:Count];
  logic [BusBits-1:0] bus   [0:Count];
  assign valid[0] = in_valid_i;
  assign bus[0]   = in_bus_i;
  for (genvar k = 0; k < Count; k++) begin : g_proc
    logic in_ready, idle;
    proof_pipelined_processor #(.Index(First + k), .Normalize(Normalize)) u_processor (
      .clk_i, .rst_ni,
      .in_valid_i(valid[k]), .in_ready_o(in_ready), .in_bus_i(bus[k]),
      .out_valid_o(valid[k+1]), .out_ready_i(1'b1), .out_bus_o(bus[k+1]),
      .idle_o(idle)
    );
    logic unused_ready;
    assign unused_ready = in_ready ^ idle;
    assign tap_valid_o[k] = valid[k+1] && (bus[k+1][BOp +: 3] == OpSurface);
    assign tap_intensity_o[k*3*IntW +: 3*IntW] = bus[k+1][BInt +: 3*IntW];
  end
  assign out_valid_o = valid[Count];
  assign out_bus_o   = bus[Count];
endmodule

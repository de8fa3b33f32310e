// proof_linked_pipeline: a fully pipelined pipeline (Pipelined = 1 of proof_pipeline.sv) split
// over chips of ChipPairs light pairs each and chained through the inter-chip link
// (docs/rtl.md "The inter-chip link"): chip 0 holds the decoder, processor 0 and pairs
// 1 .. ChipPairs; chip c > 0 pairs c ChipPairs + 1 .. (c + 1) ChipPairs (the last one the pairs
// left), each a proof_segment with a proof_link_rx in front and, but for the last chip, a
// proof_link_tx behind. What one chip hands the next goes through link[c] (LinkPins wires, two
// bits each a cycle); the end of the stage is proof_pipeline.sv's. The same commands, outputs and
// one command per cycle as proof_pipeline.sv with Pipelined = 1: every processor past a chip
// boundary puts each command out 2 cycles later per boundary before it (LINK_LATENCY; the
// co-simulation's expectations, proof_timing::pipelined::linked_latencies).
module proof_linked_pipeline #(
  parameter integer LightPairs = 10,
  parameter integer ChipPairs  = 2,
  parameter integer Normalize  = 1,
  localparam integer Processors = 2 * LightPairs + 1,
  localparam integer Chips = (LightPairs + ChipPairs - 1) / ChipPairs,
  `include "proof_profile.vh"
  ,
  `include "proof_link.vh"
) (
  input  logic                              clk_i,
  input  logic                              rst_ni,
  input  logic                              cmd_valid_i,
  output logic                              cmd_ready_o,
  input  logic [CmdBits-1:0]                cmd_i,
  output logic                              out_valid_o,
  input  logic                              out_ready_i,
  output logic [3*IntW-1:0]                 out_intensity_o,
  output logic [TagBits-1:0]                out_tag_o,
  output logic [Processors-1:0]             tap_valid_o,
  output logic [Processors*3*IntW-1:0]      tap_intensity_o
);
  // Each chip's input and output (the decoder's bus into chip 0).
  logic               chip_in_valid  [0:Chips-1];
  logic [BusBits-1:0] chip_in_bus    [0:Chips-1];
  logic               chip_out_valid [0:Chips-1];
  logic [BusBits-1:0] chip_out_bus   [0:Chips-1];

  proof_decoder #(.LightPairs(LightPairs), .Normalize(Normalize)) u_decoder (
    .clk_i, .rst_ni, .cmd_valid_i, .cmd_ready_o, .cmd_i,
    .bus_valid_o(chip_in_valid[0]), .bus_ready_i(1'b1), .bus_o(chip_in_bus[0])
  );

  for (genvar c = 0; c < Chips; c++) begin : g_chip
    localparam integer First = (c == 0) ? 0 : 2 * ChipPairs * c + 1;
    localparam integer Last  = (2 * ChipPairs * (c + 1) < Processors - 1) ? 2 * ChipPairs * (c + 1) : Processors - 1;
    localparam integer Count = Last - First + 1;
    if (c > 0) begin : g_rx
      // The link from chip c - 1: its pins, then this chip's receiver.
      logic [LinkPins-1:0] link;
      proof_link_tx u_tx (
        .clk_i, .rst_ni, .valid_i(chip_out_valid[c-1]), .bus_i(chip_out_bus[c-1]), .link_o(link));
      proof_link_rx #(.FirstIndex(First)) u_rx (
        .clk_i, .rst_ni, .link_i(link), .valid_o(chip_in_valid[c]), .bus_o(chip_in_bus[c]));
    end
    proof_segment #(.First(First), .Count(Count), .Normalize(Normalize)) u_segment (
      .clk_i, .rst_ni,
      .in_valid_i(chip_in_valid[c]), .in_bus_i(chip_in_bus[c]),
      .out_valid_o(chip_out_valid[c]), .out_bus_o(chip_out_bus[c]),
      .tap_valid_o(tap_valid_o[Last:First]),
      .tap_intensity_o(tap_intensity_o[First*3*IntW +: Count*3*IntW])
    );
  end

  // The end of the stage (proof_pipeline.sv): surfaces leave, everything else is dropped; it
  // takes every result (the pipelined processors do not stall).
  logic               end_valid;
  logic [BusBits-1:0] end_bus;
  assign end_valid       = chip_out_valid[Chips-1];
  assign end_bus         = chip_out_bus[Chips-1];
  assign out_valid_o     = end_valid && (end_bus[BOp +: 3] == OpSurface);
  assign out_intensity_o = end_bus[BInt +: 3*IntW];
  assign out_tag_o       = end_bus[BTag +: TagBits];
  logic unused_end;
  assign unused_end = ^{end_bus[BusBits-1:BInt+3*IntW], end_bus[BTag-1:BOp+3]};

`ifndef SYNTHESIS
  // ---- Assertions (simulation).
  always_ff @(posedge clk_i) begin
    if (rst_ni) begin
      // Accept-always: the end of the stage takes every surface in its cycle.
      OutputTaken: assert (!out_valid_o || out_ready_i)
        else $error("linked pipeline: a surface not taken (no stall in this design)");
    end
  end
  initial ChipsHoldThePairs: assert (Chips >= 1 && ChipPairs >= 1);
`endif
endmodule

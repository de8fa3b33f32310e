// proof_synth_chip: one chip of the linked fully pipelined pipeline (rtl/proof_linked_pipeline.sv)
// as it sits between two others, for the synthesis: the link's receiver on its input, the light
// pairs of the chip (processors First .. First + 2 ChipPairs - 1, a proof_segment), the link's
// transmitter on its output, and nothing else: its pins are the two links (LinkPins each, two
// bits a pin a cycle), the clock and the reset. rtl/synth/run.sh places it with every pin
// located on a ball of the package (an LPF from rtl/synth/pins-PACKAGE.txt), so that it fits the
// package or fails. (The first chip has the decoder and processor 0 in place of a receiver, the
// last the end of the stage in place of a transmitter: seg-norm-r2-pipelined measures the first.)
module proof_synth_chip #(
  parameter integer First     = 5,
  parameter integer ChipPairs = 2,
  parameter integer Normalize = 1,
  `include "proof_profile.vh"
  ,
  `include "proof_link.vh"
) (
  input  wire                clk_i,
  input  wire                rst_ni,
  input  wire [LinkPins-1:0] link_i,
  output wire [LinkPins-1:0] link_o
);
  localparam integer Count = 2 * ChipPairs;
  wire               in_valid, out_valid;
  wire [BusBits-1:0] in_bus, out_bus;
  proof_link_rx #(.FirstIndex(First)) u_rx (
    .clk_i, .rst_ni, .link_i, .valid_o(in_valid), .bus_o(in_bus));
  proof_segment #(.First(First), .Count(Count), .Normalize(Normalize)) u_segment (
    .clk_i, .rst_ni, .in_valid_i(in_valid), .in_bus_i(in_bus),
    .out_valid_o(out_valid), .out_bus_o(out_bus), .tap_valid_o(), .tap_intensity_o());
  proof_link_tx u_tx (.clk_i, .rst_ni, .valid_i(out_valid), .bus_i(out_bus), .link_o);
endmodule

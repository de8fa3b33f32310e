// proof_link_rx: the receiving end of the inter-chip link (proof_link_tx.sv; docs/rtl.md "The
// inter-chip link"): an IDDRX1F per pin at the core clock, Q0 the bit of the high half (the
// word's even bit), Q1 the low half's (its odd bit), both put out at the rising edge; the bus
// restored from the link word (proof_link.vh: the fields not sent are 0), valid where op is not
// 0. From the sending processor's output register to this output: ODDRX1F's input registers
// (one edge), the pin, IDDRX1F's output registers (one edge more): the next processor's input
// register takes the bus 2 cycles later than on one chip (proof_timing::pipelined::LINK_LATENCY).
// FirstIndex is the index of the processor it feeds: not processor 0 (k_a does not cross).
module proof_link_rx #(
  parameter integer FirstIndex = 1,
  `include "proof_profile.vh"
  ,
  `include "proof_link.vh"
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic [LinkPins-1:0] link_i,
  output logic                valid_o,
  output logic [BusBits-1:0]  bus_o
);
  logic [2*LinkPins-1:0] word;
  for (genvar p = 0; p < LinkPins; p++) begin : g_pin
    IDDRX1F u_iddr (.D(link_i[p]), .SCLK(clk_i), .RST(!rst_ni), .Q0(word[2*p]), .Q1(word[2*p+1]));
  end
  // The bus from the spans of proof_link.vh; what did not cross is 0.
  always_comb begin
    bus_o = '0;
    bus_o[LSpan0 +: LWidth0] = word[0 +: LWidth0];
    bus_o[LSpan1 +: LWidth1] = word[LWidth0 +: LWidth1];
    bus_o[LSpan2 +: LWidth2] = word[LWidth0 + LWidth1 +: LWidth2];
    bus_o[LSpan3 +: LWidth3] = word[LWidth0 + LWidth1 + LWidth2 +: LWidth3];
  end
  assign valid_o = (word[BOp +: 3] != 3'd0);
  if (2 * LinkPins > LinkBits) begin : g_spare
    logic unused_spare;   // the odd pin's second bit
    assign unused_spare = word[2*LinkPins-1];
  end

  // k_a is not sent: the processor fed is a light processor.
  if (FirstIndex < 1) begin : g_first_check
    $fatal(1, "proof_link_rx: feeds processor 0, whose k_a the link does not carry");
  end
endmodule

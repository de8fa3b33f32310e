// proof_link_tx: the sending end of the inter-chip link of a fully pipelined pipeline split
// over chips (docs/rtl.md "The inter-chip link"). It takes the last processor's output of its
// chip every cycle (valid and bus, both registers there) and puts the fields the next chip needs
// (proof_link.vh: LinkBits of the BusBits) onto LinkPins pins, two bits a pin a cycle: an
// ODDRX1F per pin at the core clock, D0 (the word's even bit) in the clock's high half, D1 (its
// odd bit) in the low half. One word a cycle: the link keeps the pipeline's object per cycle.
// No fabric register of its own: the ODDRX1F's input registers take the processor's output
// registers (the bit selection is wiring; an invalid cycle's op forced to 0 is an AND).
// proof_link_rx.sv restores the bus 2 cycles later than the next processor would have taken it
// on the same chip (proof_timing::pipelined::LINK_LATENCY). For simulation the vendor primitive is a behavioural model
// (rtl/sim/proof_ecp5_ddr_sim.sv, not in rtl/proof.f: the synthesis maps ODDRX1F to the I/O
// logic of the pin).
module proof_link_tx #(
  `include "proof_profile.vh"
  ,
  `include "proof_link.vh"
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic                valid_i,
  input  logic [BusBits-1:0]  bus_i,
  output logic [LinkPins-1:0] link_o
);
  // The spans of proof_link.vh, LSB first; op 0 where no command; the odd pin's second bit 0.
  logic [2*LinkPins-1:0] word;
  assign word = (2 * LinkPins)'({bus_i[LSpan3 +: LWidth3], bus_i[LSpan2 +: LWidth2], bus_i[LSpan1 +: LWidth1],
                                 bus_i[BFlags], valid_i ? bus_i[BOp +: 3] : 3'd0});
  logic unused_bus;   // what does not cross (proof_link.vh)
  assign unused_bus = ^{bus_i[BusBits-1:LSpan3+LWidth3], bus_i[LSpan3-1:LSpan2+LWidth2],
                        bus_i[LSpan2-1:LSpan1+LWidth1], bus_i[LSpan1-1:BFlags+1]};
  for (genvar p = 0; p < LinkPins; p++) begin : g_pin
    ODDRX1F u_oddr (.SCLK(clk_i), .RST(!rst_ni), .D0(word[2*p]), .D1(word[2*p+1]), .Q(link_o[p]));
  end

  // The bus layout the link word assumes (proof_link.vh): the spans it sends are contiguous.
  if (BFlags != BOp + 3 || LWidth0 != 4 || BLKind != BSlot + SlotBits || BHalf != BLKind + 2 || BOpens != BHalf + 1
      || BVecA != BCoef + 9 * CoefW || BVecB != BVecA + 3 * VecW || BM != BVecB + 3 * VecW
      || BTag != BM + ExpBits || BInt != BTag + TagBits) begin : g_layout_check
    $fatal(1, "proof_link_tx: the bus layout is not the one proof_link.vh sends");
  end

`ifndef SYNTHESIS
  // ---- Assertions (simulation).
  always_ff @(posedge clk_i) begin
    if (rst_ni) begin
      // A command never has op 0 (the decoder's OpcodeValid): op 0 can stand for no command.
      ValidHasAnOpcode: assert (!valid_i || bus_i[BOp +: 3] != 3'd0)
        else $error("link tx: a valid command with op 0");
      // What is not sent is 0 past the first chip's processor 0 (the decoder's zeros, passed
      // unchanged by the pipelined processors): BEye, BEyeOn, BFactor.
      HandedOnWordsZero: assert (!valid_i || bus_i[BusBits-1:BInt+3*IntW] == '0)
        else $error("link tx: a word past the paper is not 0");
    end
  end
`endif
endmodule

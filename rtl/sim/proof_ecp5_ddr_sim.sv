// Behavioural models of the two ECP5 I/O primitives of the inter-chip link (proof_link_tx.sv,
// proof_link_rx.sv), for simulation only (Verilator: crates/rtl-cosim; rtl/sim.f, not
// rtl/proof.f: the synthesis maps ODDRX1F / IDDRX1F to the pins' I/O logic, Yosys's own
// blackboxes). Port names as Lattice's. The model of the pin is ideal: the receiver samples each
// half-cycle's bit at the far end of its half (on a board the receiving clock's phase is set so,
// e.g. by the PLL; not modelled). Race free: the pin is a function of registers only (the two
// registers' XOR), and each sampling register reads it before the edge's updates.
//
// ODDRX1F: D0, D1 taken at the rising edge of SCLK; Q = D0 in the high half that follows, D1 in
// the low half. RST (active high, asynchronous) clears.
module ODDRX1F (
  input  wire SCLK,
  input  wire RST,
  input  wire D0,
  input  wire D1,
  output wire Q
);
  reg d1_q, pos_q, neg_q;
  always @(posedge SCLK or posedge RST) begin
    if (RST) begin
      d1_q  <= 1'b0;
      pos_q <= 1'b0;
    end else begin
      d1_q  <= D1;
      pos_q <= D0 ^ neg_q;      // Q = D0 from this edge
    end
  end
  always @(negedge SCLK or posedge RST) begin
    if (RST) neg_q <= 1'b0;
    else     neg_q <= d1_q ^ pos_q;   // Q = D1 from this edge
  end
  assign Q = pos_q ^ neg_q;
endmodule

// IDDRX1F: the bit of the high half (sampled as it ends, at the falling edge) and of the low
// half (at the rising edge), put out together at that rising edge: Q0 the high half's, Q1 the
// low half's. RST (active high, asynchronous) clears.
module IDDRX1F (
  input  wire D,
  input  wire SCLK,
  input  wire RST,
  output reg  Q0,
  output reg  Q1
);
  reg high_q;
  always @(negedge SCLK or posedge RST) begin
    if (RST) high_q <= 1'b0;
    else     high_q <= D;
  end
  always @(posedge SCLK or posedge RST) begin
    if (RST) begin
      Q0 <= 1'b0;
      Q1 <= 1'b0;
    end else begin
      Q0 <= high_q;
      Q1 <= D;
    end
  end
endmodule

// proof_dot: N.A of the dot product unit, clamped to [0, 1] and rounded half up onto DotBits
// (crates/fixed/src/format.rs Dot::clamp_round). The three products N_c A_c come from the
// processor's shared multiplier bank (proof_processor.sv, step DOT). A negative dot product
// contributes nothing; only an unnormalized N longer than 1 reaches the saturation at 1.0.
module proof_dot #(
  parameter integer VecBits     = 16,
  parameter integer VecFracBits = 13,
  parameter integer DotBits     = 15,
  parameter integer ProdBits    = 34
) (
  input  wire [3*ProdBits-1:0] product_i,   // N_c * A_c, each exact (2 VecBits bits of it)
  output wire [DotBits:0]      dot_o
);
  localparam integer Shift     = 2 * VecFracBits - DotBits;
  localparam integer ExactBits = 2 * VecBits + 2;
  function automatic signed [ExactBits-1:0] widen(input [2*VecBits-1:0] x);
    widen = {{2{x[2*VecBits-1]}}, x};
  endfunction
  wire signed [ExactBits-1:0] p0 = widen(product_i[0*ProdBits +: 2*VecBits]);
  wire signed [ExactBits-1:0] p1 = widen(product_i[1*ProdBits +: 2*VecBits]);
  wire signed [ExactBits-1:0] p2 = widen(product_i[2*ProdBits +: 2*VecBits]);
  generate
    if (ProdBits > 2 * VecBits) begin : g_high
      wire unused_high = ^{product_i[0*ProdBits+2*VecBits +: ProdBits-2*VecBits],
                           product_i[1*ProdBits+2*VecBits +: ProdBits-2*VecBits],
                           product_i[2*ProdBits+2*VecBits +: ProdBits-2*VecBits]};
    end
  endgenerate
  wire signed [ExactBits-1:0] exact   = p0 + p1 + p2;
  wire signed [ExactBits-1:0] half    = 1 <<< (Shift - 1);
  wire signed [ExactBits-1:0] rounded = (exact + half) >>> Shift;
  localparam signed [ExactBits-1:0] OneExt = 1 <<< DotBits;
  assign dot_o = (exact <= 0)        ? {(DotBits+1){1'b0}} :
                 (rounded > OneExt)  ? OneExt[DotBits:0] : rounded[DotBits:0];

`ifndef SYNTHESIS
  // ---- Assertions (simulation): N.A lies in [0, 1.0].
  always_comb DotInUnitRange: assert ({1'b0, dot_o} <= {1'b0, OneExt[DotBits:0]});
`endif
endmodule

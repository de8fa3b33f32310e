// proof_recip: the attenuation unit's reciprocal (past the paper, docs/shading.md;
// crates/fixed/src/unit.rs AttenuationUnit::factor): 1/q of the attenuation denominator q in
// the dot format, built like the 1/sqrt unit without the parity: a leading-one detector gives
// q = 2^msb (1 + f), one interpolated table 1/(1 + f) (its interpolation on the processor's bank
// channel 2, or a multiplier of its own), and a shift by msb - AttFracBits. One step, ARCP: the
// result is combinational from q_i and the product. q <= 1.0 gives 1.0 (the factor saturates
// at 1: a light is never brightened, docs/interpretations.md). Requires TableFracBits >= DotBits
// (the shift is a right shift for every q > 1.0).
module proof_recip #(
  parameter integer AttBits       = 16,
  parameter integer AttFracBits   = 10,
  parameter integer DotBits       = 15,
  parameter integer IndexBits     = 5,
  parameter integer TableFracBits = 15,
  parameter integer Interpolation = 1,
  parameter integer MulBits       = 17,
  parameter         File          = "recip.hex",
  localparam integer ProdBits     = 2 * MulBits
) (
  input  wire                clk_i,
  input  wire                arcp_i,       // the step ARCP (for the assertion only)
  input  wire [AttBits-1:0]  q_i,
  output wire [MulBits-1:0]  interp_a_o,   // slope * rest, to the bank
  output wire [MulBits-1:0]  interp_b_o,
  input  wire [ProdBits-1:0] interp_i,
  output wire [DotBits:0]    factor_o
);
  localparam integer MsbBits   = $clog2(AttBits);
  localparam integer TableBits = TableFracBits + 3;
  localparam integer EntryBits = TableFracBits + 2;
  localparam integer RestBits  = TableFracBits - IndexBits;
  localparam integer RestW     = (RestBits > 0) ? RestBits : 1;
  localparam [DotBits:0] One   = {1'b1, {DotBits{1'b0}}};

  wire [MsbBits-1:0]       msb;
  wire [TableFracBits-1:0] mant;
  proof_leading_one #(.Width(AttBits), .FracBits(TableFracBits)) u_lod (
    .x_i(q_i), .msb_o(msb), .mant_o(mant)
  );
  wire signed [TableBits-1:0] value;
  wire signed [EntryBits-1:0] slope;
  wire signed [RestW:0]       rest;
  proof_table #(.IndexBits(IndexBits), .FracBits(TableFracBits), .Interpolation(Interpolation),
                .File(File)) u_table (.clk_i, .load_i(1'b0), .mant_i(mant), .slope_o(slope),
                                      .rest_o(rest), .product_i(interp_i[EntryBits+RestW:0]),
                                      .value_o(value));
  assign interp_a_o = {{(MulBits-EntryBits){slope[EntryBits-1]}}, slope};
  assign interp_b_o = {{(MulBits-RestW-1){1'b0}}, rest};
  wire unused_interp_high = ^interp_i[ProdBits-1:EntryBits+RestW+1];

  // 1/q = R 2^-TableFracBits 2^-(msb - AttFracBits): onto DotBits fraction bits by a right
  // shift of TableFracBits - DotBits + msb - AttFracBits (>= 0 for q > 1.0), rounded half up
  // as (2R + 2^s) >> (s + 1).
  localparam integer ShiftBits = $clog2(TableFracBits + AttBits + 2);
  localparam integer BaseInt   = TableFracBits - DotBits - AttFracBits;
  localparam signed [ShiftBits:0] Base = BaseInt[ShiftBits:0];
  wire signed [ShiftBits:0] shift_s = $signed({1'b0, {(ShiftBits-MsbBits){1'b0}}, msb}) + Base;
  wire [ShiftBits-1:0] shift = shift_s[ShiftBits-1:0];
  wire unused_shift_sign = shift_s[ShiftBits];
  wire signed [TableBits+1:0] twice   = {value[TableBits-1], value, 1'b0};
  wire signed [TableBits+1:0] bias    = $signed({{(TableBits+1){1'b0}}, 1'b1} << shift);
  wire signed [TableBits+1:0] rounded = (twice + bias) >>> (shift + 1'b1);
  localparam signed [TableBits+1:0] OneExt = {{(TableBits+1-DotBits){1'b0}}, One};
  localparam [AttBits-1:0] AttOne = {{(AttBits-AttFracBits-1){1'b0}}, 1'b1, {AttFracBits{1'b0}}};
  assign factor_o = (q_i <= AttOne || rounded > OneExt) ? One : rounded[DotBits:0];

`ifdef SYNTHESIS
  wire unused_arcp = arcp_i;
`else
  // 1/q lies in [0, 1.0] in ARCP (outside it the bank's product belongs to another step).
  always @(posedge clk_i) if (arcp_i) RecipInUnitRange: assert ({1'b0, factor_o} <= {1'b0, One});
`endif
endmodule

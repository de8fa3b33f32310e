// proof_rsqrt: the 1/sqrt(x) unit and the vector normalization built on it (section 3.3,
// Figure 2; crates/fixed/src/unit.rs RsqrtUnit::normalize), as three registered steps on the
// processor's shared multiplier bank (proof_processor.sv drives the bank from this unit's
// operands in these steps):
//   NDOT  s = v.v exactly: the bank squares the three components (the split dot product unit)
//   NLUT  leading one of s, table of its parity (its interpolation on bank channel 2),
//         shift = FracBits + floor(msb/2) - VecFracBits
//   NMUL  v_c * T on the bank, rounded half up by the shift, saturated (comb. out)
//   ADIST (past the paper, any step after NLUT while square and T hold) |v| = s * (1/sqrt s):
//         the mantissa 1.f of s times T on one bank channel, shifted back by 2 TableFracBits -
//         ceil(msb/2), rounded half up, saturated at the vector format's largest value
//         (RsqrtUnit::length; comb. out, with its saturation flag)
// vec_i must hold still from NDOT to NMUL (the processor's xvec_q does); the result is valid
// (combinationally) during NMUL. The zero vector stays zero. Requires TableFracBits >=
// VecFracBits (a right shift) and T < 2^(MulBits-1) (checked below).
module proof_rsqrt #(
  parameter integer VecBits       = 16,
  parameter integer VecFracBits   = 13,
  parameter integer IndexBits     = 5,
  parameter integer TableFracBits = 15,
  parameter integer Interpolation = 1,
  parameter integer MulBits       = 17,
  parameter         EvenFile      = "rsqrt_even.hex",
  parameter         OddFile       = "rsqrt_odd.hex",
  localparam integer ProdBits     = 2 * MulBits
) (
  input  wire                   clk_i,
  input  wire                   ndot_i,     // the steps: NDOT, NLUT load the unit's registers
  input  wire                   nlut_i,
  input  wire                   nmul_i,     // (for the assertion only)
  input  wire [3*VecBits-1:0]   vec_i,
  // Operands for the bank: NDOT v_c * v_c, NLUT slope * rest (channel 2), NMUL v_c * T.
  output wire [3*MulBits-1:0]   ndot_a_o,
  output wire [MulBits-1:0]     nlut_a_o,
  output wire [MulBits-1:0]     nlut_b_o,
  output wire [3*MulBits-1:0]   nmul_b_o,
  input  wire [3*ProdBits-1:0]  product_i,
  input  wire [ProdBits-1:0]    interp_i,   // NLUT's slope * rest (bank channel 2, or its own multiplier)
  output wire [3*VecBits-1:0]   vec_o,
  // ADIST: 1.f * T on one bank channel; |v| in the vector format (>= 0).
  output wire [MulBits-1:0]     dist_a_o,
  output wire [MulBits-1:0]     dist_b_o,
  input  wire [ProdBits-1:0]    dist_product_i,
  output wire [VecBits-1:0]     length_o,
  output wire                   length_sat_o
);
  // s <= 3 * 2^(2 VecBits - 2) < 2^(2 VecBits).
  localparam integer SquareBits = 2 * VecBits;
  localparam integer MsbBits    = $clog2(SquareBits);
  localparam integer TableBits  = TableFracBits + 3;
  localparam integer EntryBits  = TableFracBits + 2;
  localparam integer RestBits   = TableFracBits - IndexBits;
  localparam integer RestW      = (RestBits > 0) ? RestBits : 1;
  localparam integer ShiftBits  = MsbBits + 1;

  genvar c;
  wire signed [ProdBits-1:0] p [0:2];
  generate
    for (c = 0; c < 3; c = c + 1) begin : g_ops
      wire signed [VecBits-1:0] comp = vec_i[c*VecBits +: VecBits];
      assign ndot_a_o[c*MulBits +: MulBits] = {{(MulBits-VecBits){comp[VecBits-1]}}, comp};
      assign p[c] = product_i[c*ProdBits +: ProdBits];
    end
  endgenerate

  // ---- NDOT: the square length, exactly (each square < 2^(2 VecBits - 2)).
  // The sum < 3 * 2^(2 VecBits - 2) fits SquareBits: unsigned, without a carry out.
  wire [SquareBits-1:0] square_d = p[0][SquareBits-1:0] + p[1][SquareBits-1:0] + p[2][SquareBits-1:0];
  reg  [SquareBits-1:0] square_q;
  always @(posedge clk_i) if (ndot_i) square_q <= square_d;

  // ---- NLUT: range reduction s = 2^msb (1 + f) and the table of msb's parity: both tables
  // are read, the parity picks the segment that goes to the bank and the value that comes back.
  wire [MsbBits-1:0]       msb;
  wire [TableFracBits-1:0] mant;
  proof_leading_one #(.Width(SquareBits), .FracBits(TableFracBits)) u_lod (
    .x_i(square_q), .msb_o(msb), .mant_o(mant)
  );
  wire signed [TableBits-1:0] even_value, odd_value;
  wire signed [EntryBits-1:0] even_slope, odd_slope;
  wire signed [RestW:0]       even_rest, odd_rest;
  wire signed [EntryBits+RestW:0] interp = interp_i[EntryBits+RestW:0];
  wire unused_interp_high = ^interp_i[ProdBits-1:EntryBits+RestW+1];
  proof_table #(.IndexBits(IndexBits), .FracBits(TableFracBits), .Interpolation(Interpolation),
                .File(EvenFile)) u_even (.clk_i, .load_i(1'b0), .mant_i(mant), .slope_o(even_slope), .rest_o(even_rest),
                                        .product_i(interp), .value_o(even_value));
  proof_table #(.IndexBits(IndexBits), .FracBits(TableFracBits), .Interpolation(Interpolation),
                .File(OddFile)) u_odd (.clk_i, .load_i(1'b0), .mant_i(mant), .slope_o(odd_slope), .rest_o(odd_rest),
                                      .product_i(interp), .value_o(odd_value));
  wire signed [EntryBits-1:0] slope = msb[0] ? odd_slope : even_slope;
  assign nlut_a_o = {{(MulBits-EntryBits){slope[EntryBits-1]}}, slope};
  assign nlut_b_o = {{(MulBits-RestW-1){1'b0}}, even_rest};  // the same rest in both tables
  wire unused_odd_rest = ^odd_rest;

  // 1/sqrt(s) = T / 2^TableFracBits * 2^-(floor(msb/2) - VecFracBits): the product v_c * T has
  // VecFracBits + TableFracBits fraction bits, so it goes back by TableFracBits + floor(msb/2)
  // - VecFracBits (>= 0 under the width rule above).
  localparam integer ShiftBaseInt = TableFracBits - VecFracBits;
  localparam [ShiftBits-1:0] ShiftBase = ShiftBaseInt[ShiftBits-1:0];
  reg signed [TableBits-1:0] rsqrt_q;
  reg [ShiftBits-1:0]        shift_q;
  reg                        zero_q;
  always @(posedge clk_i) begin
    if (nlut_i) begin
      rsqrt_q <= msb[0] ? odd_value : even_value;
      shift_q <= ShiftBase + {2'b0, msb[MsbBits-1:1]};
      zero_q  <= (square_q == {SquareBits{1'b0}});
    end
  end

  // ---- NMUL: each component times T (T >= 0), rounded half up ((2p + 2^s) >> (s + 1) for any
  // s >= 0), saturated into [-2^(VecBits-1), 2^(VecBits-1) - 1].
  localparam signed [ProdBits+1:0] VecMax = (1 <<< (VecBits - 1)) - 1;
  localparam signed [ProdBits+1:0] VecMin = -(1 <<< (VecBits - 1));
  // T >= 0 goes to the bank in its low TBits bits (the assertion below checks the rest are 0).
  localparam integer TBits = (TableBits < MulBits) ? TableBits : MulBits - 1;
  wire [MulBits-1:0] t_operand = {{(MulBits-TBits){1'b0}}, rsqrt_q[TBits-1:0]};
  generate
    if (TBits < TableBits) begin : g_t_high
      wire unused_rsqrt_high = ^rsqrt_q[TableBits-1:TBits];
    end
    for (c = 0; c < 3; c = c + 1) begin : g_comp
      assign nmul_b_o[c*MulBits +: MulBits] = t_operand;
      wire signed [ProdBits+1:0]      twice   = {p[c][ProdBits-1], p[c], 1'b0};
      wire signed [ProdBits+1:0]      bias    = $signed({{(ProdBits+1){1'b0}}, 1'b1} << shift_q);
      wire signed [ProdBits+1:0]      rounded = (twice + bias) >>> (shift_q + 1'b1);
      wire signed [VecBits-1:0]       sat     = (rounded > VecMax) ? VecMax[VecBits-1:0] :
                                                (rounded < VecMin) ? VecMin[VecBits-1:0] :
                                                rounded[VecBits-1:0];
      assign vec_o[c*VecBits +: VecBits] = zero_q ? {VecBits{1'b0}} : sat;
    end
  endgenerate

  // ---- ADIST: s = 2^msb (1.f) with 2 VecFracBits fraction bits, 1/sqrt s = T 2^-(TableFracBits
  // + floor(msb/2) - VecFracBits): |v| 2^VecFracBits = (1.f 2^TableFracBits) T 2^-(2 TableFracBits
  // - ceil(msb/2)). The shift is at least 2 TableFracBits - VecBits > 0.
  assign dist_a_o = {{(MulBits-TableFracBits-1){1'b0}}, 1'b1, mant};
  assign dist_b_o = t_operand;
  localparam integer DistBaseInt = 2 * TableFracBits;
  localparam [ShiftBits:0] DistBase = DistBaseInt[ShiftBits:0];
  localparam [ShiftBits:0] OneShift = 1;
  wire [ShiftBits:0] msb_wide = {{(ShiftBits+1-MsbBits){1'b0}}, msb};
  wire [ShiftBits:0] half_up = (msb_wide + OneShift) >> 1;   // ceil(msb/2)
  wire [ShiftBits:0] dist_shift = DistBase - half_up;
  wire signed [ProdBits+1:0] dist_twice   = {dist_product_i[ProdBits-1], dist_product_i, 1'b0};
  wire signed [ProdBits+1:0] dist_bias    = $signed({{(ProdBits+1){1'b0}}, 1'b1} << dist_shift);
  wire signed [ProdBits+1:0] dist_rounded = (dist_twice + dist_bias) >>> (dist_shift + 1'b1);
  assign length_sat_o = !zero_q && (dist_rounded > VecMax);
  assign length_o = zero_q ? {VecBits{1'b0}} : length_sat_o ? VecMax[VecBits-1:0] :
                    dist_rounded[VecBits-1:0];

`ifndef SYNTHESIS
  // T = 1/sqrt fits the bank's signed operand (true of every shipped profile: T <= 1.0 + one
  // LSB; docs/rtl.md, the multiplier bank).
  always @(posedge clk_i) if (nmul_i) RsqrtFitsBank: assert (rsqrt_q >= 0 && rsqrt_q < (1 <<< (MulBits - 1)));
`endif
endmodule

// proof_exponent: the exponentiation unit (section 3.1, Figure 1; crates/fixed/src/unit.rs
// ExponentUnit::pow): d^m = 2^-(m * -log2 d) by a log table, a multiplier by the object's own
// m, and an antilog table with a shifter. Three registered steps on the processor's shared
// multiplier bank (proof_processor.sv drives the bank from this unit's operands in them):
//   PLUT  (with LogStep) the log table's segment of d, registered
//   PLOG  d = 2^(msb - DotBits) (1 + f): lambda = (DotBits - msb) - log2(1 + f) >= 0
//         (the log table's interpolation on bank channel 1)
//   PMUL  y = m * lambda = n + g (integer n, fraction g): channel 0 multiplies m by the low
//         MulBits - 1 bits of lambda, channel 1 by the rest; the antilog table's segment of g
//         is registered at its end
//   PEXP  2^-g from the registered segment (its interpolation on channel 0), shifted right by
//         n + TableFracBits - DotBits (comb. out)
// d and m must hold still from PLOG to PEXP (the processor's dot_q and command register do);
// the result is valid during PEXP. The two lookups use different channels so that no timing
// path runs from the log lookup through a multiplier into the antilog's shifter (a path that
// no step takes: the bank is shared, its paths are not). d = 0 gives 0; m = 0 or d = 1.0 gives 1.0. Requires
// TableFracBits >= DotBits and lambda < 2^(2 (MulBits - 1)).
module proof_exponent #(
  parameter integer DotBits       = 15,
  parameter integer ExpBits       = 10,
  parameter integer LogIndexBits  = 6,
  parameter integer ExpIndexBits  = 6,
  parameter integer TableFracBits = 15,
  parameter integer Interpolation = 1,
  parameter integer MulBits       = 17,
  parameter integer LogStep       = 0,   // 1: the log lookup has a step of its own (PLUT)
  parameter         LogFile       = "log.hex",
  parameter         ExpFile       = "exp.hex",
  localparam integer ProdBits     = 2 * MulBits
) (
  input  wire                  clk_i,
  input  wire                  plut_i,      // the steps: PLUT, PLOG, PMUL load the unit's registers
  input  wire                  plog_i,
  input  wire                  pmul_i,
  input  wire [DotBits:0]      dot_i,
  input  wire [ExpBits-1:0]    m_i,
  // Operands for the bank: PLOG slope * rest on channel 1, PEXP on 0, PMUL m * lambda on 0 and 1.
  output wire [MulBits-1:0]    plog_a_o,
  output wire [MulBits-1:0]    plog_b_o,
  output wire [2*MulBits-1:0]  pmul_a_o,
  output wire [2*MulBits-1:0]  pmul_b_o,
  output wire [MulBits-1:0]    pexp_a_o,
  output wire [MulBits-1:0]    pexp_b_o,
  input  wire [2*ProdBits-1:0] product_i,   // channels 0 and 1 (PMUL)
  input  wire [ProdBits-1:0]   plog_product_i,  // PLOG's slope * rest (channel 1, or its own multiplier)
  input  wire [ProdBits-1:0]   pexp_product_i,  // PEXP's slope * rest (channel 0, or its own multiplier)
  output wire [DotBits:0]      pow_o
);
  localparam integer TableBits   = TableFracBits + 3;
  localparam integer EntryBits   = TableFracBits + 2;
  localparam integer MsbBits     = $clog2(DotBits);
  // lambda < (DotBits + 1) * 2^TableFracBits.
  localparam integer IntBits     = $clog2(DotBits + 2);
  localparam integer LambdaBits  = IntBits + TableFracBits;
  localparam integer YBits       = ExpBits + LambdaBits;
  localparam integer LowBits     = MulBits - 1;              // lambda bits per channel
  localparam integer HighBits    = LambdaBits - LowBits;     // 1 .. LowBits (checked below)
  localparam integer LogRest     = (TableFracBits - LogIndexBits > 0) ? TableFracBits - LogIndexBits : 1;
  localparam integer ExpRest     = (TableFracBits - ExpIndexBits > 0) ? TableFracBits - ExpIndexBits : 1;
  localparam [DotBits:0] One     = {1'b1, {DotBits{1'b0}}};

  wire signed [ProdBits-1:0] p0 = product_i[0 +: ProdBits];
  wire signed [ProdBits-1:0] p1 = product_i[ProdBits +: ProdBits];

  // ---- PLOG
  wire [MsbBits-1:0]       msb;
  wire [TableFracBits-1:0] mant;
  proof_leading_one #(.Width(DotBits), .FracBits(TableFracBits)) u_lod (
    .x_i(dot_i[DotBits-1:0]), .msb_o(msb), .mant_o(mant)
  );
  wire signed [TableBits-1:0] log_value;
  wire signed [EntryBits-1:0] log_slope;
  wire signed [LogRest:0]     log_rest;
  proof_table #(.IndexBits(LogIndexBits), .FracBits(TableFracBits), .Interpolation(Interpolation),
                .Registered(LogStep), .File(LogFile)) u_log (.clk_i, .load_i(plut_i), .mant_i(mant), .slope_o(log_slope), .rest_o(log_rest),
                                       .product_i(plog_product_i[EntryBits+LogRest:0]), .value_o(log_value));
  assign plog_a_o = {{(MulBits-EntryBits){log_slope[EntryBits-1]}}, log_slope};
  assign plog_b_o = {{(MulBits-LogRest-1){1'b0}}, log_rest};
  localparam [IntBits:0] DotBitsInt = DotBits[IntBits:0];
  wire signed [LambdaBits+1:0] exponent_int = $signed({1'b0, DotBitsInt - {{(IntBits+1-MsbBits){1'b0}}, msb},
                                                      {TableFracBits{1'b0}}});
  wire signed [LambdaBits+1:0] lambda_d = exponent_int -
      {{(LambdaBits+2-TableBits){log_value[TableBits-1]}}, log_value};
  reg  [LambdaBits-1:0] lambda_q;
  always @(posedge clk_i) begin
    // max(0, .): a table entry just above log2(1+f) at f = 0 must not make lambda negative.
    if (plog_i) lambda_q <= lambda_d[LambdaBits+1] ? {LambdaBits{1'b0}} : lambda_d[LambdaBits-1:0];
  end
  wire unused_lambda = lambda_d[LambdaBits];

  // ---- PMUL: y = m * lambda_low + (m * lambda_high << LowBits), both products exact.
  wire [MulBits-1:0] m_operand = {{(MulBits-ExpBits){1'b0}}, m_i};
  assign pmul_a_o = {m_operand, m_operand};
  assign pmul_b_o = {{(MulBits-HighBits){1'b0}}, lambda_q[LambdaBits-1:LowBits],
                     1'b0, lambda_q[LowBits-1:0]};
  reg [YBits-1:0] y_q;
  wire [YBits-1:0] y_d = p0[YBits-1:0] + (p1[YBits-1:0] << LowBits);
  always @(posedge clk_i) if (pmul_i) y_q <= y_d;

  // ---- PEXP: n = y >> TableFracBits; below 2^-(DotBits + 2) rounds to 0. The segment of
  // g = y mod 1 is looked up from y_d at the end of PMUL.
  wire [YBits-TableFracBits-1:0] n = y_q[YBits-1:TableFracBits];
  wire [TableFracBits-1:0]       g = y_d[TableFracBits-1:0];
  wire unused_g = ^y_q[TableFracBits-1:0];
  localparam integer UnderflowInt = DotBits + 2;
  localparam [YBits-TableFracBits-1:0] Underflow = UnderflowInt[YBits-TableFracBits-1:0];
  wire underflow = (n >= Underflow);
  wire signed [TableBits-1:0] exp_value;
  wire signed [EntryBits-1:0] exp_slope;
  wire signed [ExpRest:0]     exp_rest;
  proof_table #(.IndexBits(ExpIndexBits), .FracBits(TableFracBits), .Interpolation(Interpolation),
                .Registered(1), .File(ExpFile)) u_exp (.clk_i, .load_i(pmul_i), .mant_i(g), .slope_o(exp_slope), .rest_o(exp_rest),
                                       .product_i(pexp_product_i[EntryBits+ExpRest:0]), .value_o(exp_value));
  assign pexp_a_o = {{(MulBits-EntryBits){exp_slope[EntryBits-1]}}, exp_slope};
  assign pexp_b_o = {{(MulBits-ExpRest-1){1'b0}}, exp_rest};
  // shift = n + TableFracBits - DotBits in [0, TableFracBits + 1]; round half up as
  // (2v + 2^s) >> (s + 1).
  localparam integer ShiftBits = $clog2(TableFracBits + 3);
  localparam integer ShiftBaseInt = TableFracBits - DotBits;
  localparam [ShiftBits-1:0] ShiftBase = ShiftBaseInt[ShiftBits-1:0];
  wire [ShiftBits-1:0] shift = ShiftBase + n[ShiftBits-1:0];
  wire signed [TableBits+1:0] twice   = {exp_value[TableBits-1], exp_value, 1'b0};
  wire signed [TableBits+1:0] bias    = $signed({{(TableBits+1){1'b0}}, 1'b1} << shift);
  wire signed [TableBits+1:0] rounded = (twice + bias) >>> (shift + 1'b1);
  localparam signed [TableBits+1:0] OneExt = {{(TableBits+1-DotBits){1'b0}}, One};
  wire [DotBits:0] clipped = (rounded > OneExt) ? One : rounded[DotBits:0];
  // d = 0 and d^0 = d^... = 1 straight from the inputs (they hold still since PLOG).
  wire zero = (dot_i == {(DotBits+1){1'b0}});
  wire one  = (m_i == {ExpBits{1'b0}}) || dot_i[DotBits];
  assign pow_o = zero      ? {(DotBits+1){1'b0}} :
                 one       ? One :
                 underflow ? {(DotBits+1){1'b0}} : clipped;
  wire unused_products = ^{p0[ProdBits-1:YBits], p1[ProdBits-1:YBits],
                           plog_product_i[ProdBits-1:EntryBits+LogRest+1],
                           pexp_product_i[ProdBits-1:EntryBits+ExpRest+1]};

`ifndef SYNTHESIS
  // lambda splits over two bank channels and m * lambda fits a product.
  initial LambdaFitsTwoChannels: assert (HighBits >= 1 && HighBits <= LowBits && YBits <= ProdBits);
`endif
endmodule

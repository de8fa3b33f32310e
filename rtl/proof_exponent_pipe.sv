// proof_exponent_pipe: the exponent unit d^m = 2^-(m * -log2 d) of proof_exponent.sv
// (crates/fixed/src/unit.rs ExponentUnit::pow), the same arithmetic as ten register stages with
// a multiplier per product, for the pipelined processor (one object per cycle; pow_o in cycle
// t + Latency is d^m of dot_i, m_i of cycle t):
//   LOD          d = 2^(msb - DotBits) (1 + f) (proof_leading_one)
//   READ, MUL    the log table (proof_table_pipe: its own multiplier)
//   LAMBDA       lambda = (DotBits - msb) - log2(1 + f), at least 0
//   MUL2         m * lambda_low, m * lambda_high (two multipliers, as the bank's two channels)
//   Y            y = m * lambda = n + g
//   READ, MUL    the antilog table of g
//   VALUE        2^-g
//   SHIFT        shifted right by n + TableFracBits - DotBits, rounded half up, clipped to 1.0;
//                d = 0 gives 0, m = 0 or d = 1.0 gives 1.0, n past DotBits + 1 gives 0
module proof_exponent_pipe #(
  parameter integer DotBits       = 15,
  parameter integer ExpBits       = 10,
  parameter integer LogIndexBits  = 6,
  parameter integer ExpIndexBits  = 6,
  parameter integer TableFracBits = 15,
  parameter integer Interpolation = 1,
  parameter integer MulBits       = 17,
  parameter         LogFile       = "log.hex",
  parameter         ExpFile       = "exp.hex",
  localparam integer Latency      = 10
) (
  input  logic               clk_i,
  input  logic [DotBits:0]   dot_i,
  input  logic [ExpBits-1:0] m_i,
  output logic [DotBits:0]   pow_o
);
  localparam integer TableBits  = TableFracBits + 3;
  localparam integer ProdBits   = 2 * MulBits;
  localparam integer MsbBits    = $clog2(DotBits);
  localparam integer IntBits    = $clog2(DotBits + 2);   // lambda < (DotBits + 1) 2^TableFracBits
  localparam integer LambdaBits = IntBits + TableFracBits;
  localparam integer YBits      = ExpBits + LambdaBits;
  localparam integer LowBits    = MulBits - 1;
  localparam integer HighBits   = LambdaBits - LowBits;
  localparam [DotBits:0] One    = {1'b1, {DotBits{1'b0}}};

  // ---- LOD; the results 0 and 1.0 are known from the inputs and wait beside the stages.
  logic [MsbBits-1:0]       msb, msb_q, msb_l;
  logic [TableFracBits-1:0] mant, mant_q;
  proof_leading_one #(.Width(DotBits), .FracBits(TableFracBits)) u_lod (
    .x_i(dot_i[DotBits-1:0]), .msb_o(msb), .mant_o(mant)
  );
  logic zero_d, one_d, zero_q, one_q, zero_s, one_s;
  assign zero_d = (dot_i == {(DotBits+1){1'b0}});
  assign one_d  = (m_i == {ExpBits{1'b0}}) || dot_i[DotBits];
  logic [ExpBits-1:0] m_q, m_l;
  always_ff @(posedge clk_i) begin
    msb_q  <= msb;
    mant_q <= mant;
    m_q    <= m_i;
    zero_q <= zero_d;
    one_q  <= one_d;
  end
  proof_delay #(.Width(2), .Depth(Latency - 2)) u_flags (
    .clk_i, .in_i({zero_q, one_q}), .out_o({zero_s, one_s})
  );

  // ---- READ, MUL of the log table; msb and m wait two stages.
  logic signed [TableBits-1:0] log_value;
  proof_table_pipe #(.IndexBits(LogIndexBits), .FracBits(TableFracBits),
                     .Interpolation(Interpolation), .File(LogFile)) u_log (
    .clk_i, .mant_i(mant_q), .sel_i(1'b0), .value_o(log_value)
  );
  proof_delay #(.Width(MsbBits + ExpBits), .Depth(2)) u_wait_log (
    .clk_i, .in_i({msb_q, m_q}), .out_o({msb_l, m_l})
  );

  // ---- LAMBDA: max(0, .): an entry just above log2(1+f) at f = 0 must not make it negative.
  localparam [IntBits:0] DotBitsInt = DotBits[IntBits:0];
  logic signed [LambdaBits+1:0] exponent_int, lambda_d;
  assign exponent_int = $signed({1'b0, DotBitsInt - {{(IntBits+1-MsbBits){1'b0}}, msb_l},
                                 {TableFracBits{1'b0}}});
  assign lambda_d = exponent_int - {{(LambdaBits+2-TableBits){log_value[TableBits-1]}}, log_value};
  logic [LambdaBits-1:0] lambda_q;
  logic [ExpBits-1:0]    m_y;
  always_ff @(posedge clk_i) begin
    lambda_q <= lambda_d[LambdaBits+1] ? {LambdaBits{1'b0}} : lambda_d[LambdaBits-1:0];
    m_y      <= m_l;
  end
  logic unused_lambda;
  assign unused_lambda = lambda_d[LambdaBits];

  // ---- MUL2: both products exact, on the operands of proof_exponent.sv's two channels.
  logic [MulBits-1:0] m_operand, low_operand, high_operand;
  assign m_operand    = {{(MulBits-ExpBits){1'b0}}, m_y};
  assign low_operand  = {1'b0, lambda_q[LowBits-1:0]};
  assign high_operand = {{(MulBits-HighBits){1'b0}}, lambda_q[LambdaBits-1:LowBits]};
  logic signed [ProdBits-1:0] p0_q, p1_q;
  always_ff @(posedge clk_i) begin
    p0_q <= $signed(m_operand) * $signed(low_operand);
    p1_q <= $signed(m_operand) * $signed(high_operand);
  end

  // ---- Y = m * lambda_low + (m * lambda_high << LowBits).
  logic [YBits-1:0] y_q;
  always_ff @(posedge clk_i) y_q <= p0_q[YBits-1:0] + (p1_q[YBits-1:0] << LowBits);
  logic unused_products;
  assign unused_products = ^{p0_q[ProdBits-1:YBits], p1_q[ProdBits-1:YBits]};

  // ---- READ, MUL of the antilog table of g = y mod 1; n waits two stages, then VALUE.
  localparam integer NBits = YBits - TableFracBits;
  logic signed [TableBits-1:0] exp_value, value_q;
  proof_table_pipe #(.IndexBits(ExpIndexBits), .FracBits(TableFracBits),
                     .Interpolation(Interpolation), .File(ExpFile)) u_exp (
    .clk_i, .mant_i(y_q[TableFracBits-1:0]), .sel_i(1'b0), .value_o(exp_value)
  );
  logic [NBits-1:0] n_t, n_q;
  proof_delay #(.Width(NBits), .Depth(2)) u_wait_exp (
    .clk_i, .in_i(y_q[YBits-1:TableFracBits]), .out_o(n_t)
  );
  always_ff @(posedge clk_i) begin
    value_q <= exp_value;
    n_q     <= n_t;
  end

  // ---- SHIFT: shift = n + TableFracBits - DotBits in [0, TableFracBits + 1]; round half up as
  // (2v + 2^s) >> (s + 1); below 2^-(DotBits + 2) rounds to 0.
  localparam integer UnderflowInt = DotBits + 2;
  localparam [NBits-1:0] Underflow = UnderflowInt[NBits-1:0];
  localparam integer ShiftBits = $clog2(TableFracBits + 3);
  localparam integer ShiftBaseInt = TableFracBits - DotBits;
  localparam [ShiftBits-1:0] ShiftBase = ShiftBaseInt[ShiftBits-1:0];
  logic [ShiftBits-1:0] shift;
  logic signed [TableBits+1:0] twice, bias, rounded;
  assign shift   = ShiftBase + n_q[ShiftBits-1:0];
  assign twice   = {value_q[TableBits-1], value_q, 1'b0};
  assign bias    = $signed({{(TableBits+1){1'b0}}, 1'b1} << shift);
  assign rounded = (twice + bias) >>> (shift + 1'b1);
  localparam signed [TableBits+1:0] OneExt = {{(TableBits+1-DotBits){1'b0}}, One};
  logic [DotBits:0] clipped;
  assign clipped = (rounded > OneExt) ? One : rounded[DotBits:0];
  always_ff @(posedge clk_i) begin
    pow_o <= zero_s ? {(DotBits+1){1'b0}} :
             one_s ? One :
             (n_q >= Underflow) ? {(DotBits+1){1'b0}} : clipped;
  end

`ifndef SYNTHESIS
  // lambda splits over two multipliers and m * lambda fits a product (proof_exponent.sv).
  initial LambdaFitsTwoMultipliers: assert (HighBits >= 1 && HighBits <= LowBits && YBits <= ProdBits);
`endif
endmodule

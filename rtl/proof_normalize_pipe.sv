// proof_normalize_pipe: the vector normalization v / |v| of proof_rsqrt.sv (crates/fixed/src/
// unit.rs RsqrtUnit::normalize), the same arithmetic as nine register stages with a multiplier
// per product, for the pipelined processor (one vector per cycle; vec_o in cycle t + Latency is
// the normalized vec_i of cycle t):
//   SQ     v_c * v_c (three multipliers)                 SUM    s = v.v exactly
//   MSB    leading one of s                              MANT   s = 2^msb (1 + f), f truncated
//   READ, MUL   the 1/sqrt table of msb's parity (proof_table_pipe: its own multiplier)
//   T      T = 1/sqrt(1 + f), the shift FracBits + floor(msb/2) - VecFracBits
//   VT     v_c * T (three multipliers)                   ROUND  rounded half up, saturated
// The leading one and the mantissa's shift (one combinational step in proof_leading_one.sv) are
// two stages here, and every product is registered before its consumer, so that no stage has
// more than one multiplier or one carry chain of any length on it. The zero vector stays zero.
module proof_normalize_pipe #(
  parameter integer VecBits       = 16,
  parameter integer VecFracBits   = 13,
  parameter integer IndexBits     = 5,
  parameter integer TableFracBits = 15,
  parameter integer Interpolation = 1,
  parameter integer MulBits       = 17,
  parameter         EvenFile      = "rsqrt_even.hex",
  parameter         OddFile       = "rsqrt_odd.hex",
  localparam integer Latency      = 9
) (
  input  logic                 clk_i,
  input  logic [3*VecBits-1:0] vec_i,
  output logic [3*VecBits-1:0] vec_o
);
  localparam integer SquareBits = 2 * VecBits;   // s <= 3 * 2^(2 VecBits - 2)
  localparam integer MsbBits    = $clog2(SquareBits);
  localparam integer TableBits  = TableFracBits + 3;
  localparam integer ProdBits   = 2 * MulBits;
  localparam integer ShiftBits  = MsbBits + 1;

  // The vector waits beside the stages until VT (its 7th register stage).
  logic [3*VecBits-1:0] vec_vt;
  proof_delay #(.Width(3*VecBits), .Depth(Latency - 2)) u_vec (.clk_i, .in_i(vec_i), .out_o(vec_vt));

  // ---- SQ and SUM: each square < 2^(2 VecBits - 2), exact; the sum fits SquareBits unsigned.
  function automatic [MulBits-1:0] sext(input [VecBits-1:0] x);
    sext = {{(MulBits-VecBits){x[VecBits-1]}}, x};
  endfunction
  logic signed [ProdBits-1:0] sq_q [0:2];
  logic [SquareBits-1:0]      square_q;
  always_ff @(posedge clk_i) begin
    for (int c = 0; c < 3; c++) begin
      sq_q[c] <= $signed(sext(vec_i[c*VecBits +: VecBits])) * $signed(sext(vec_i[c*VecBits +: VecBits]));
    end
    square_q <= sq_q[0][SquareBits-1:0] + sq_q[1][SquareBits-1:0] + sq_q[2][SquareBits-1:0];
  end
  logic unused_sq_high;
  assign unused_sq_high = ^{sq_q[0][ProdBits-1:SquareBits], sq_q[1][ProdBits-1:SquareBits],
                            sq_q[2][ProdBits-1:SquareBits]};

  // ---- MSB (round.rs msb; s = 0 gives 0, flagged by zero) and MANT (round.rs mantissa: the
  // leading one shifted to the top, the bits below it left aligned, truncated).
  logic [MsbBits-1:0]    msb_d, msb_q, msb_m;
  logic [SquareBits-1:0] square_m;
  logic                  zero_m, zero_t;
  always_comb begin
    msb_d = {MsbBits{1'b0}};
    for (int b = 0; b < SquareBits; b++) if (square_q[b]) msb_d = b[MsbBits-1:0];
  end
  always_ff @(posedge clk_i) begin
    msb_q    <= msb_d;
    square_m <= square_q;
    zero_m   <= (square_q == {SquareBits{1'b0}});
  end
  localparam integer TopInt = SquareBits - 1;
  localparam [MsbBits:0] Top = TopInt[MsbBits:0];
  logic [SquareBits-1:0]    aligned;
  logic [TableFracBits-1:0] mant_q;
  assign aligned = square_m << (Top - {1'b0, msb_q});
  logic [TableFracBits-1:0] mant_d;
  if (SquareBits - 1 >= TableFracBits) begin : g_truncate
    assign mant_d = aligned[SquareBits-2 -: TableFracBits];
    if (SquareBits - 1 > TableFracBits) begin : g_drop
      logic unused_low;
      assign unused_low = ^aligned[SquareBits-2-TableFracBits:0];
    end
  end else begin : g_extend
    assign mant_d = {aligned[SquareBits-2:0], {(TableFracBits-SquareBits+1){1'b0}}};
  end
  logic unused_top;
  assign unused_top = aligned[SquareBits-1];
  always_ff @(posedge clk_i) begin
    mant_q <= mant_d;
    msb_m  <= msb_q;
    zero_t <= zero_m;
  end

  // ---- READ, MUL: the table of msb's parity (the parity waits beside the mantissa).
  logic signed [TableBits-1:0] value;
  proof_table_pipe #(.IndexBits(IndexBits), .FracBits(TableFracBits), .Interpolation(Interpolation),
                     .Tables(2), .File(EvenFile), .File2(OddFile)) u_table (
    .clk_i, .mant_i(mant_q), .sel_i(msb_m[0]), .value_o(value)
  );
  // The shift and the zero flag wait two stages for the table.
  localparam integer ShiftBaseInt = TableFracBits - VecFracBits;
  localparam [ShiftBits-1:0] ShiftBase = ShiftBaseInt[ShiftBits-1:0];
  logic [ShiftBits-1:0] shift_m, shift_t, shift_q, shift_r;
  logic                 zero_q, zero_p, zero_r;
  assign shift_m = ShiftBase + {2'b0, msb_m[MsbBits-1:1]};
  proof_delay #(.Width(ShiftBits + 1), .Depth(2)) u_wait (
    .clk_i, .in_i({shift_m, zero_t}), .out_o({shift_t, zero_q})
  );

  // ---- T: 1/sqrt(s) = T / 2^TableFracBits * 2^-(floor(msb/2) - VecFracBits).
  logic signed [TableBits-1:0] rsqrt_q;
  always_ff @(posedge clk_i) begin
    rsqrt_q <= value;
    shift_q <= shift_t;
    zero_p  <= zero_q;
  end

  // ---- VT: v_c * T (T >= 0, in its low TBits bits as on the shared bank of proof_rsqrt.sv).
  localparam integer TBits = (TableBits < MulBits) ? TableBits : MulBits - 1;
  logic [MulBits-1:0] t_operand;
  assign t_operand = {{(MulBits-TBits){1'b0}}, rsqrt_q[TBits-1:0]};
  logic signed [ProdBits-1:0] p_q [0:2];
  always_ff @(posedge clk_i) begin
    for (int c = 0; c < 3; c++) begin
      p_q[c] <= $signed({{(MulBits-VecBits){vec_vt[c*VecBits+VecBits-1]}}, vec_vt[c*VecBits +: VecBits]})
                * $signed(t_operand);
    end
    shift_r <= shift_q;
    zero_r  <= zero_p;
  end

  // ---- ROUND: (2p + 2^s) >> (s + 1), saturated into [-2^(VecBits-1), 2^(VecBits-1) - 1].
  localparam signed [ProdBits+1:0] VecMax = (1 <<< (VecBits - 1)) - 1;
  localparam signed [ProdBits+1:0] VecMin = -(1 <<< (VecBits - 1));
  logic [3*VecBits-1:0] vec_d;
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      logic signed [ProdBits+1:0] twice, bias, rounded;
      twice   = {p_q[c][ProdBits-1], p_q[c], 1'b0};
      bias    = $signed({{(ProdBits+1){1'b0}}, 1'b1} << shift_r);
      rounded = (twice + bias) >>> (shift_r + 1'b1);
      vec_d[c*VecBits +: VecBits] = zero_r ? {VecBits{1'b0}} :
                                    (rounded > VecMax) ? VecMax[VecBits-1:0] :
                                    (rounded < VecMin) ? VecMin[VecBits-1:0] : rounded[VecBits-1:0];
    end
  end
  always_ff @(posedge clk_i) vec_o <= vec_d;
  if (TBits < TableBits) begin : g_t_high
    logic unused_rsqrt_high;
    assign unused_rsqrt_high = ^rsqrt_q[TableBits-1:TBits];
  end

`ifndef SYNTHESIS
  // T = 1/sqrt fits a signed MulBits operand (as on the bank: proof_rsqrt.sv RsqrtFitsBank).
  always_ff @(posedge clk_i) begin
    RsqrtFitsOperand: assert (zero_p || (rsqrt_q >= 0 && rsqrt_q < (1 <<< (MulBits - 1))))
      else $error("normalize: 1/sqrt %0d does not fit the multiplier", rsqrt_q);
  end
`endif
endmodule

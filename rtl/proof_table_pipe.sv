// proof_table_pipe: the interpolated look-up table of proof_table.sv (crates/fixed/src/table.rs
// Table::lookup), value = base[i] + round_half_up(slope[i] * r, FracBits - IndexBits), as two
// register stages for the pipelined processor (one object per cycle):
//   READ  the segment {slope, base} of the mantissa's top IndexBits (of File, or of File2 where
//         sel_i: the 1/sqrt unit's two parities), and the rest r, registered
//   MUL   slope * r on a multiplier of its own, registered with the base
// value_o (combinational after MUL) is the value of the mantissa given two cycles before. Same
// ROM files (`proof tables`), same arithmetic as proof_table.sv.
module proof_table_pipe #(
  parameter integer IndexBits     = 6,
  parameter integer FracBits      = 15,
  parameter integer Interpolation = 1,
  parameter integer Tables        = 1,   // 2: a second ROM (File2), picked by sel_i
  parameter         File          = "table.hex",
  parameter         File2         = "table.hex",
  localparam integer EntryBits    = FracBits + 2,
  localparam integer RestBits     = FracBits - IndexBits,
  localparam integer RestW        = (RestBits > 0) ? RestBits : 1
) (
  input  logic                        clk_i,
  input  logic [FracBits-1:0]         mant_i,
  input  logic                        sel_i,
  output logic signed [FracBits+2:0]  value_o
);
  localparam integer Entries = 1 << IndexBits;
  logic [2*EntryBits-1:0] rom  [0:Entries-1];
  initial $readmemh(File, rom);

  logic [IndexBits > 0 ? IndexBits-1 : 0 : 0] index;
  if (IndexBits > 0) begin : g_index
    assign index = mant_i[FracBits-1 -: IndexBits];
  end else begin : g_single
    assign index = 1'b0;
  end

  // ---- READ
  logic [2*EntryBits-1:0] entry_d, entry_q;
  logic [RestW:0]         rest_d, rest_q;
  if (Tables > 1) begin : g_second
    logic [2*EntryBits-1:0] rom2 [0:Entries-1];
    initial $readmemh(File2, rom2);
    assign entry_d = sel_i ? rom2[index] : rom[index];
  end else begin : g_one
    assign entry_d = rom[index];
    logic unused_sel;
    assign unused_sel = sel_i;
  end
  if (Interpolation != 0 && RestBits > 0) begin : g_rest
    assign rest_d = {1'b0, mant_i[RestW-1:0]};
  end else begin : g_no_rest
    assign rest_d = {(RestW+1){1'b0}};
  end
  always_ff @(posedge clk_i) begin
    entry_q <= entry_d;
    rest_q  <= rest_d;
  end

  // ---- MUL: slope * r exactly (|slope| < 2^(EntryBits-1), 0 <= r < 2^RestW).
  logic signed [EntryBits-1:0]       slope, base, base_q;
  logic signed [EntryBits+RestW:0]   product_q;
  assign slope = entry_q[2*EntryBits-1:EntryBits];
  assign base  = entry_q[EntryBits-1:0];
  always_ff @(posedge clk_i) begin
    product_q <= slope * $signed(rest_q);
    base_q    <= base;
  end

  // ---- value: round half up onto the entry's LSB (adder before shifter), as proof_table.sv.
  if (Interpolation != 0 && RestBits > 0) begin : g_interp
    logic signed [EntryBits+RestBits:0] half, rounded;
    assign half    = 1 << (RestBits-1);
    assign rounded = (product_q + half) >>> RestBits;
    assign value_o = base_q + $signed(rounded[EntryBits:0]);
    logic unused_high;
    assign unused_high = ^rounded[EntryBits+RestBits:EntryBits+1];
  end else begin : g_flat
    assign value_o = {base_q[EntryBits-1], base_q};
    logic unused_flat;
    assign unused_flat = ^product_q;
  end
  logic unused_mant;
  assign unused_mant = ^mant_i;
endmodule

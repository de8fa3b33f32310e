// proof_shadow_counter: the shadow-polygon counter of section 3.3. A shadow polygon of this
// processor's light opens (+1) or closes (-1) a shadow polyhedron; new pixel resets it (before
// the command it travels with counts); the object is lit only at 0. Signed and saturating: a
// count that would leave [-2^(Bits-1), 2^(Bits-1) - 1] is dropped (processor.rs shadow()).
module proof_shadow_counter #(
  parameter integer Bits = 6
) (
  input  logic clk_i,
  input  logic rst_ni,
  input  logic clear_i,   // new pixel
  input  logic count_i,   // a shadow polygon of this light
  input  logic opens_i,   // +1 (opens) or -1 (closes)
  output logic lit_o
);
  localparam signed [Bits-1:0] Max = (1 <<< (Bits - 1)) - 1;
  localparam signed [Bits-1:0] Min = -(1 <<< (Bits - 1));
  logic signed [Bits-1:0] count_q;
  wire signed [Bits-1:0] start = clear_i ? {Bits{1'b0}} : count_q;
  wire at_bound = opens_i ? (start == Max) : (start == Min);
  wire signed [Bits-1:0] step = opens_i ? 1 : -1;
  wire signed [Bits-1:0] count_d = (count_i && !at_bound) ? start + step : start;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) count_q <= {Bits{1'b0}};
    else         count_q <= count_d;
  end
  assign lit_o = (count_q == {Bits{1'b0}});

`ifndef SYNTHESIS
  // ---- Assertions (simulation).
  logic signed [Bits-1:0] start_q;
  logic                   counted_q, opens_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) counted_q <= 1'b0;
    else         counted_q <= count_i;
  end
  always_ff @(posedge clk_i) begin
    start_q <= start;
    opens_q <= opens_i;
  end
  always_ff @(posedge clk_i) begin
    if (rst_ni) begin
      // A count moves the counter by one, or not at all at its bound: it never wraps.
      CounterNeverWraps: assert (!counted_q || count_q == start_q ||
                                 (opens_q ? count_q == start_q + 1 : count_q == start_q - 1))
        else $error("shadow counter: %0d -> %0d", start_q, count_q);
    end
  end
`endif
endmodule

// proof_delay: a fixed delay of Depth cycles for the data that travel beside a pipelined unit
// (proof_pipelined_processor.sv): out_o in cycle t is in_i of cycle t - Depth. No enable (the
// pipelined processor accepts a command every cycle and never stalls) and no reset (the valid
// bits travel in registers of their own that are reset; data beside an invalid one is never
// used). Depth 0 is a wire.
module proof_delay #(
  parameter integer Width = 1,
  parameter integer Depth = 1
) (
  input  logic             clk_i,
  input  logic [Width-1:0] in_i,
  output logic [Width-1:0] out_o
);
  if (Depth == 0) begin : g_wire
    assign out_o = in_i;
    logic unused_clk;
    assign unused_clk = clk_i;
  end else begin : g_regs
    logic [Width-1:0] stage_q [0:Depth-1];
    always_ff @(posedge clk_i) begin
      stage_q[0] <= in_i;
      for (int s = 1; s < Depth; s++) stage_q[s] <= stage_q[s-1];
    end
    assign out_o = stage_q[Depth-1];
  end
endmodule

// proof_pipeline: the shading stage of one pipeline (section 3.2): the command decoder and
// 2 (P + R) + 1 = 2 LightPairs + 1 processors, processor 0 ambient, pair l = processors 2l-1
// (diffuse) and 2l (specular); the hand-over into a pair is the diffuse processor's first cycle
// (profile timing.handover; with Pipelined, fully pipelined processors without a hand-over
// cycle). Shadow polygons and loads leave the stage at its end (section 3.3);
// surfaces come out with their intensity and tag. tap_* shows each processor's output transfers
// of surfaces (for the co-simulation's per-processor check). The profile and the bus layout come
// from the generated proof_profile.vh.
module proof_pipeline #(
  parameter integer LightPairs = 2,
  parameter integer Normalize  = 0,
  parameter integer LookupMuls = 0,   // proof_processor.sv
  // 0: the paper's light model; 1: past it (spot cones, attenuation, a local viewer; the
  // multi-cycle processors of the version including normalization). proof_processor.sv,
  // docs/rtl-lightmodel.md. The fully pipelined processors have the paper's only.
  parameter integer LightModel = 1,
  // 0: each processor's ready comes from the next one's (a chain through all processors);
  // 1: all of them at once by a parallel-prefix network over the processors' registered idle
  // and valid, ceil(log2(Processors + 1)) levels deep. The same function: the same cycles.
  parameter integer ReadyLookahead = 0,
  // 1: fully pipelined processors (proof_pipelined_processor.sv): a command taken every cycle,
  // each out a fixed latency later (proof_timing::pipelined); LookupMuls does not apply (every
  // product has its multiplier) and the ready network is trivial (every processor is ready).
  parameter integer Pipelined = 0,
  localparam integer Processors = 2 * LightPairs + 1,
  `include "proof_profile.vh"
) (
  input  logic                              clk_i,
  input  logic                              rst_ni,
  input  logic                              cmd_valid_i,
  output logic                              cmd_ready_o,
  input  logic [CmdBits-1:0]                cmd_i,
  output logic                              out_valid_o,
  input  logic                              out_ready_i,
  output logic [3*IntW-1:0]                 out_intensity_o,
  output logic [TagBits-1:0]                out_tag_o,
  output logic [Processors-1:0]             tap_valid_o,
  output logic [Processors*3*IntW-1:0]      tap_intensity_o
);
  logic               in_valid  [0:Processors-1];
  logic               in_ready  [0:Processors-1];
  logic [BusBits-1:0] in_bus    [0:Processors-1];
  logic               out_valid [0:Processors-1];
  logic               out_ready [0:Processors-1];
  logic [BusBits-1:0] out_bus   [0:Processors-1];
  logic               idle      [0:Processors-1];
  logic               lookahead [0:Processors-1] /* verilator split_var */;  // ReadyLookahead: each in_ready

  proof_decoder #(.LightPairs(LightPairs), .Normalize(Normalize)) u_decoder (
    .clk_i, .rst_ni, .cmd_valid_i, .cmd_ready_o, .cmd_i,
    .bus_valid_o(in_valid[0]), .bus_ready_i((ReadyLookahead != 0) ? lookahead[0] : in_ready[0]),
    .bus_o(in_bus[0])
  );

  for (genvar i = 0; i < Processors; i++) begin : g_proc
    if (i > 0) begin : g_link
      assign in_valid[i]    = out_valid[i-1];
      assign out_ready[i-1] = (ReadyLookahead != 0) ? lookahead[i] : in_ready[i];
      assign in_bus[i]      = out_bus[i-1];
    end
    if (Pipelined != 0) begin : g_pipelined
      proof_pipelined_processor #(.Index(i), .Normalize(Normalize)) u_processor (
        .clk_i, .rst_ni,
        .in_valid_i(in_valid[i]), .in_ready_o(in_ready[i]), .in_bus_i(in_bus[i]),
        .out_valid_o(out_valid[i]), .out_ready_i(out_ready[i]), .out_bus_o(out_bus[i]),
        .idle_o(idle[i])
      );
    end else begin : g_multicycle
      proof_processor #(.Index(i), .Normalize(Normalize), .LookupMuls(LookupMuls),
                        .LightModel(LightModel)) u_processor (
        .clk_i, .rst_ni,
        .in_valid_i(in_valid[i]), .in_ready_o(in_ready[i]), .in_bus_i(in_bus[i]),
        .out_valid_o(out_valid[i]), .out_ready_i(out_ready[i]), .out_bus_o(out_bus[i]),
        .idle_o(idle[i])
      );
    end
    assign tap_valid_o[i] = out_valid[i] && out_ready[i] && (out_bus[i][BOp +: 3] == OpSurface);
    assign tap_intensity_o[i*3*IntW +: 3*IntW] = out_bus[i][BInt +: 3*IntW];
  end

  // The end of the stage: surfaces leave, everything else is dropped here.
  localparam integer Last = Processors - 1;
  logic last_surface;
  assign last_surface    = (out_bus[Last][BOp +: 3] == OpSurface);
  assign out_valid_o     = out_valid[Last] && last_surface;
  logic end_ready;   // the stage's end takes what the last processor offers
  assign end_ready       = last_surface ? out_ready_i : 1'b1;
  assign out_ready[Last] = end_ready;
  assign out_intensity_o = out_bus[Last][BInt +: 3*IntW];
  assign out_tag_o       = out_bus[Last][BTag +: TagBits];

  // ---- The ready network (ReadyLookahead): ready_i = idle_i || (valid_i && ready_{i+1}), the
  // end's ready the stage's own; as a carry chain's generate / propagate, a Kogge-Stone prefix
  // over elements 0..Processors (the last the end: generate = its ready, propagate = 0).
  localparam integer Levels = $clog2(Processors + 1);
  logic gen  [0:Levels][0:Processors] /* verilator split_var */;
  logic prop [0:Levels][0:Processors] /* verilator split_var */;
  for (genvar k = 0; k <= Processors; k++) begin : g_prefix_in
    if (k < Processors) begin : g_proc_elem
      assign gen[0][k]  = idle[k];
      assign prop[0][k] = out_valid[k];
    end else begin : g_end_elem
      assign gen[0][k]  = end_ready;
      assign prop[0][k] = 1'b0;
    end
  end
  for (genvar l = 1; l <= Levels; l++) begin : g_level
    for (genvar k = 0; k <= Processors; k++) begin : g_elem
      if (k + (1 << (l - 1)) <= Processors) begin : g_combine
        assign gen[l][k]  = gen[l-1][k] || (prop[l-1][k] && gen[l-1][k + (1 << (l - 1))]);
        assign prop[l][k] = prop[l-1][k] && prop[l-1][k + (1 << (l - 1))];
      end else begin : g_pass
        assign gen[l][k]  = gen[l-1][k];
        assign prop[l][k] = prop[l-1][k];
      end
    end
  end
  for (genvar k = 0; k < Processors; k++) begin : g_lookahead
    assign lookahead[k] = gen[Levels][k];
  end
  logic [Processors:0] unused_prop;
  for (genvar k = 0; k <= Processors; k++) begin : g_unused
    assign unused_prop[k] = prop[Levels][k];
  end
  wire unused_prefix = ^{unused_prop, gen[Levels][Processors]};

`ifndef SYNTHESIS
  // ---- Assertions (simulation).
  logic held_q;
  logic [3*IntW+TagBits-1:0] held_q_out;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) held_q <= 1'b0;
    else         held_q <= out_valid_o && !out_ready_i;
  end
  always_ff @(posedge clk_i) held_q_out <= {out_tag_o, out_intensity_o};
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (rst_ni) begin
      // A surface offered at the end of the stage stays offered, unchanged, until taken.
      ValidHeldUntilReady: assert (!held_q || (out_valid_o && {out_tag_o, out_intensity_o} == held_q_out))
        else $error("pipeline: result withdrawn or changed while not taken");
      // The ready network computes what the chain does.
      for (int k = 0; k < Processors; k++)
        ReadyNetworkIsTheChain: assert (lookahead[k] == in_ready[k])
          else $error("pipeline: ready of processor %0d", k);
    end
  end
`endif
endmodule

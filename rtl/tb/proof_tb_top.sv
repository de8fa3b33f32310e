// proof_tb_top: the co-simulation top. Both processor versions of one profile in one Verilator
// model (one build): sel_i picks the pipeline a stream drives. The profile's widths, table files
// and Table 4 cycles and the bus layout come from proof_profile.vh, written by `proof tables` (the
// generator the golden model shares); SimplePairs / NormalizingPairs (-G) give each pipeline's P + R.
// With Pipelined = 1 and ChipPairs > 0 a third pipeline (sel_i = 2): the normalizing one split
// over chips of ChipPairs pairs, chained through the inter-chip link (proof_linked_pipeline.sv).
module proof_tb_top #(
  parameter integer SimplePairs      = 2,
  parameter integer NormalizingPairs = 3,
  parameter integer LookupMuls       = 0,   // both pipelines (proof_processor.sv)
  parameter integer LightModel       = 1,   // both pipelines (proof_processor.sv)
  parameter integer ReadyLookahead   = 0,   // both pipelines (proof_pipeline.sv)
  parameter integer Pipelined        = 0,   // both pipelines (proof_pipeline.sv)
  parameter integer ChipPairs        = 0,   // Pipelined: the linked pipeline's pairs a chip (0: none)
  localparam integer MaxProcessors = 2 * ((SimplePairs > NormalizingPairs) ? SimplePairs : NormalizingPairs) + 1,
  `include "proof_profile.vh"
) (
  input  wire                            clk_i,
  input  wire                            rst_ni,
  input  wire [1:0]                      sel_i,          // 0: without, 1: including normalization, 2: linked
  input  wire                            cmd_valid_i,
  output wire                            cmd_ready_o,
  input  wire [CmdBits-1:0]              cmd_i,
  output wire                            out_valid_o,
  output wire [3*IntW-1:0]               out_intensity_o,
  output wire [TagBits-1:0]              out_tag_o,
  output wire [MaxProcessors-1:0]        tap_valid_o,
  output wire [MaxProcessors*3*IntW-1:0] tap_intensity_o
);
  localparam integer IW3 = 3 * (IntensityBits + 1);
  localparam integer NS = 2 * SimplePairs + 1, NN = 2 * NormalizingPairs + 1;
  wire [2:0] ready, valid;
  wire [IW3-1:0] intensity [0:2];
  wire [TagBits-1:0] tag [0:2];
  wire [NS-1:0] tap_valid_s;
  wire [NN-1:0] tap_valid_n;
  wire [NS*IW3-1:0] tap_int_s;
  wire [NN*IW3-1:0] tap_int_n;

`define PROOF_TB_PIPELINE(NAME, PAIRS, NORM, IDX, TV, TI) \
  proof_pipeline #(.LightPairs(PAIRS), .Normalize(NORM), .LookupMuls(LookupMuls), \
    .LightModel(LightModel), \
    .ReadyLookahead(ReadyLookahead), .Pipelined(Pipelined)) NAME ( \
    .clk_i, .rst_ni, .cmd_valid_i(cmd_valid_i && (sel_i == 2'(IDX))), .cmd_ready_o(ready[IDX]), \
    .cmd_i, .out_valid_o(valid[IDX]), .out_ready_i(1'b1), .out_intensity_o(intensity[IDX]), \
    .out_tag_o(tag[IDX]), .tap_valid_o(TV), .tap_intensity_o(TI));

  `PROOF_TB_PIPELINE(u_simple, SimplePairs, 0, 1'b0, tap_valid_s, tap_int_s)
  `PROOF_TB_PIPELINE(u_normalizing, NormalizingPairs, 1, 1'b1, tap_valid_n, tap_int_n)

  // The linked pipeline: the normalizing one over chips (its taps the same size).
  wire [NN-1:0]     tap_valid_l;
  wire [NN*IW3-1:0] tap_int_l;
  if (Pipelined != 0 && ChipPairs > 0) begin : g_linked
    proof_linked_pipeline #(.LightPairs(NormalizingPairs), .ChipPairs(ChipPairs), .Normalize(1)) u_linked (
      .clk_i, .rst_ni, .cmd_valid_i(cmd_valid_i && (sel_i == 2'd2)), .cmd_ready_o(ready[2]),
      .cmd_i, .out_valid_o(valid[2]), .out_ready_i(1'b1), .out_intensity_o(intensity[2]),
      .out_tag_o(tag[2]), .tap_valid_o(tap_valid_l), .tap_intensity_o(tap_int_l));
  end else begin : g_unlinked
    assign ready[2] = 1'b0;
    assign valid[2] = 1'b0;
    assign intensity[2] = '0;
    assign tag[2] = '0;
    assign tap_valid_l = '0;
    assign tap_int_l = '0;
  end

  assign cmd_ready_o     = ready[sel_i];
  assign out_valid_o     = valid[sel_i];
  assign out_intensity_o = intensity[sel_i];
  assign out_tag_o       = tag[sel_i];
  // The smaller pipeline's taps, zero-extended to MaxProcessors (a replication by zero would
  // be illegal where the sizes are equal).
  wire [MaxProcessors-1:0]     tv_s = {{MaxProcessors{1'b0}}, tap_valid_s};
  wire [MaxProcessors-1:0]     tv_n = {{MaxProcessors{1'b0}}, tap_valid_n};
  wire [MaxProcessors*IW3-1:0] ti_s = {{(MaxProcessors*IW3){1'b0}}, tap_int_s};
  wire [MaxProcessors*IW3-1:0] ti_n = {{(MaxProcessors*IW3){1'b0}}, tap_int_n};
  wire [MaxProcessors-1:0]     tv_l = {{MaxProcessors{1'b0}}, tap_valid_l};
  wire [MaxProcessors*IW3-1:0] ti_l = {{(MaxProcessors*IW3){1'b0}}, tap_int_l};
  assign tap_valid_o     = (sel_i == 2'd2) ? tv_l : sel_i[0] ? tv_n : tv_s;
  assign tap_intensity_o = (sel_i == 2'd2) ? ti_l : sel_i[0] ? ti_n : ti_s;
endmodule

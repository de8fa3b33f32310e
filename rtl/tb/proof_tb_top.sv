// proof_tb_top: the co-simulation top. Both processor versions of one profile in one Verilator
// model (one build): sel_i picks the pipeline a stream drives. The profile's widths, table files
// and Table 4 cycles and the bus layout come from proof_profile.vh, written by `proof tables` (the
// generator the golden model shares); SimplePairs / NormalizingPairs (-G) give each pipeline's P + R.
module proof_tb_top #(
  parameter integer SimplePairs      = 2,
  parameter integer NormalizingPairs = 3,
  parameter integer LookupMuls       = 0,   // both pipelines (proof_processor.sv)
  parameter integer LightModel       = 1,   // both pipelines (proof_processor.sv)
  parameter integer ReadyLookahead   = 0,   // both pipelines (proof_pipeline.sv)
  parameter integer Pipelined        = 0,   // both pipelines (proof_pipeline.sv)
  localparam integer MaxProcessors = 2 * ((SimplePairs > NormalizingPairs) ? SimplePairs : NormalizingPairs) + 1,
  `include "proof_profile.vh"
) (
  input  wire                            clk_i,
  input  wire                            rst_ni,
  input  wire                            sel_i,          // 0: without, 1: including normalization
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
  wire [1:0] ready, valid;
  wire [IW3-1:0] intensity [0:1];
  wire [TagBits-1:0] tag [0:1];
  wire [NS-1:0] tap_valid_s;
  wire [NN-1:0] tap_valid_n;
  wire [NS*IW3-1:0] tap_int_s;
  wire [NN*IW3-1:0] tap_int_n;

`define PROOF_TB_PIPELINE(NAME, PAIRS, NORM, IDX, TV, TI) \
  proof_pipeline #(.LightPairs(PAIRS), .Normalize(NORM), .LookupMuls(LookupMuls), \
    .LightModel(LightModel), \
    .ReadyLookahead(ReadyLookahead), .Pipelined(Pipelined)) NAME ( \
    .clk_i, .rst_ni, .cmd_valid_i(cmd_valid_i && (sel_i == IDX)), .cmd_ready_o(ready[IDX]), \
    .cmd_i, .out_valid_o(valid[IDX]), .out_ready_i(1'b1), .out_intensity_o(intensity[IDX]), \
    .out_tag_o(tag[IDX]), .tap_valid_o(TV), .tap_intensity_o(TI));

  `PROOF_TB_PIPELINE(u_simple, SimplePairs, 0, 1'b0, tap_valid_s, tap_int_s)
  `PROOF_TB_PIPELINE(u_normalizing, NormalizingPairs, 1, 1'b1, tap_valid_n, tap_int_n)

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
  assign tap_valid_o     = sel_i ? tv_n : tv_s;
  assign tap_intensity_o = sel_i ? ti_n : ti_s;
endmodule

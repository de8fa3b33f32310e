// proof_synth_top: a synthesis wrapper that gives one processor (Unit = 0), a whole pipeline
// (Unit = 1) or one chip's segment of a fully pipelined pipeline (Unit = 2, below) few enough
// pins for the iCE40 packages (the UP5K's SG48 has 39): the command arrives 8 bits at a time
// into a shift register and the result leaves 8 bits at a time through a multiplexer
// (out_sel_i). The wrapper's registers and multiplexer are counted in the figures of
// docs/rtl.md (a few hundred logic cells); the paths it adds are register to register.
module proof_synth_top #(
  parameter integer Unit       = 0,
  parameter integer Normalize  = 0,
  parameter integer Index      = 2,
  parameter integer LightPairs = 1,
  parameter integer LookupMuls = 0,
  parameter integer LightModel = 1,   // proof_processor.sv: 0 the paper's light model
  parameter integer ReadyLookahead = 0,
  parameter integer Pipelined  = 0,
  `include "proof_profile.vh"
) (
  input  wire       clk_i,
  input  wire       rst_ni,
  input  wire [7:0] in_byte_i,
  input  wire       in_shift_i,
  input  wire       in_valid_i,
  output wire       in_ready_o,
  input  wire       out_ready_i,
  output wire       out_valid_o,
  input  wire [6:0] out_sel_i,
  output wire [7:0] out_byte_o
);
  localparam integer InBits  = (Unit == 0) ? BusBits : CmdBits;
  localparam integer OutBits = (Unit == 1) ? 3 * IntW + TagBits : BusBits;
  reg [InBits-1:0]  in_q;
  reg [OutBits+7:0] out_q;
  always @(posedge clk_i) if (in_shift_i) in_q <= {in_q[InBits-9:0], in_byte_i};
  wire              valid;
  wire [OutBits-1:0] result;
  generate
    if (Unit == 0) begin : g_processor
      if (Pipelined != 0) begin : g_pipelined
        proof_pipelined_processor #(.Index(Index), .Normalize(Normalize)) u_unit (
          .clk_i, .rst_ni, .in_valid_i, .in_ready_o, .in_bus_i(in_q),
          .out_valid_o(valid), .out_ready_i, .out_bus_o(result), .idle_o());
      end else begin : g_multicycle
        proof_processor #(.Index(Index), .Normalize(Normalize), .LookupMuls(LookupMuls),
                          .LightModel(LightModel)) u_unit (
          .clk_i, .rst_ni, .in_valid_i, .in_ready_o, .in_bus_i(in_q),
          .out_valid_o(valid), .out_ready_i, .out_bus_o(result), .idle_o());
      end
    end else if (Unit == 2) begin : g_segment
      // Unit = 2 (with Pipelined = 1): one chip's share of a fully pipelined pipeline split
      // over chips at processor boundaries: the decoder and processors 0 .. 2 LightPairs, wired
      // as proof_pipeline.sv wires them with Pipelined = 1 (every processor ready, no ready
      // network), the last processor's whole bus out (the next chip's input): unlike the end of
      // a pipeline, where only intensity and tag leave, no delay line of the last processor is
      // trimmed.
      localparam integer Procs = 2 * LightPairs + 1;
      // Processor i's input at bit i * BusBits of seg_bus, its output at (i + 1) * BusBits.
      wire [Procs:0]               seg_valid;
      wire [(Procs+1)*BusBits-1:0] seg_bus;
      proof_decoder #(.LightPairs(LightPairs), .Normalize(Normalize)) u_decoder (
        .clk_i, .rst_ni, .cmd_valid_i(in_valid_i), .cmd_ready_o(in_ready_o), .cmd_i(in_q),
        .bus_valid_o(seg_valid[0]), .bus_ready_i(1'b1), .bus_o(seg_bus[0 +: BusBits]));
      for (genvar i = 0; i < Procs; i++) begin : g_proc
        proof_pipelined_processor #(.Index(i), .Normalize(Normalize)) u_processor (
          .clk_i, .rst_ni, .in_valid_i(seg_valid[i]), .in_ready_o(), .in_bus_i(seg_bus[i*BusBits +: BusBits]),
          .out_valid_o(seg_valid[i+1]), .out_ready_i(1'b1), .out_bus_o(seg_bus[(i+1)*BusBits +: BusBits]),
          .idle_o());
      end
      assign valid  = seg_valid[Procs];
      assign result = seg_bus[Procs*BusBits +: BusBits];
    end else begin : g_pipeline
      proof_pipeline #(.LightPairs(LightPairs), .Normalize(Normalize), .LookupMuls(LookupMuls),
                       .LightModel(LightModel), .ReadyLookahead(ReadyLookahead),
                       .Pipelined(Pipelined)) u_unit (
        .clk_i, .rst_ni, .cmd_valid_i(in_valid_i), .cmd_ready_o(in_ready_o), .cmd_i(in_q),
        .out_valid_o(valid), .out_ready_i, .out_intensity_o(result[3*IntW-1:0]),
        .out_tag_o(result[OutBits-1:3*IntW]), .tap_valid_o(), .tap_intensity_o());
    end
  endgenerate
  always @(posedge clk_i) if (valid && out_ready_i) out_q <= {8'd0, result};
  assign out_valid_o = valid;
  assign out_byte_o = out_q[{out_sel_i, 3'b000} +: 8];
endmodule

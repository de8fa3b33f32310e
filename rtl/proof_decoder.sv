// proof_decoder: the command decoder in front of processor 0 (section 3.2). It takes one
// command per transfer (docs/rtl.md "Command word") and starts it on the bus with I_in = 0
// (processor 0's input). new frame / new scanline / new pixel arrive as flags on the next
// command (profile timing.marker = 0: no cycles of their own). Loading mode and pixel mode are
// told apart by the flags and loads; the mode is checked (assertions), it steers nothing: each
// processor acts on the command's own opcode. (The frame / scanline / pixel counters of earlier
// versions drove no logic and are gone; the co-simulation knows each surface's pixel.)
module proof_decoder #(
  parameter integer LightPairs = 2,
  parameter integer Normalize  = 0,
  `include "proof_profile.vh"
) (
  input  logic               clk_i,
  input  logic               rst_ni,
  input  logic               cmd_valid_i,
  output logic               cmd_ready_o,
  input  logic [CmdBits-1:0] cmd_i,
  output logic               bus_valid_o,
  input  logic               bus_ready_i,
  output logic [BusBits-1:0] bus_o
);
  assign cmd_ready_o = bus_ready_i;
  assign bus_valid_o = cmd_valid_i;
  // I_in = 0; nothing handed on yet (BEye, BEyeOn, BFactor: written by the processors).
  assign bus_o = {{(BusBits-CmdBits){1'b0}}, cmd_i};

`ifndef SYNTHESIS
  // ---- Assertions (simulation): the command stream's rules (docs/stream.md).
  localparam [SlotBits-1:0] MaxSlot = LightPairs[SlotBits-1:0];
  logic [2:0] op, flags;
  logic [SlotBits-1:0] slot;
  logic accept;
  assign op     = cmd_i[BOp +: 3];
  assign flags  = cmd_i[BFlags +: 3];
  assign slot   = cmd_i[BSlot +: SlotBits];
  assign accept = cmd_valid_i && bus_ready_i;
  // Pixel mode: after a marker flag, until the next load.
  logic pixel_mode_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) pixel_mode_q <= 1'b0;
    else if (accept && flags != 3'b000) pixel_mode_q <= 1'b1;
    else if (accept && (op == OpDefine || op == OpRedefine || op == OpDelete)) pixel_mode_q <= 1'b0;
  end
  always_ff @(posedge clk_i) begin
    if (rst_ni && accept) begin
      OpcodeValid: assert (op >= OpDefine && op <= OpShadow) else $error("decoder: opcode %0d", op);
      // Objects belong to a pixel: pixel mode.
      ObjectInPixelMode: assert (!(op == OpSurface || op == OpShadow) || pixel_mode_q || flags != 3'b000);
      // Slots exist: 0 (ambient) ..= LightPairs; shadow polygons belong to a light.
      LoadSlotExists: assert (op == OpSurface || op == OpShadow || slot <= MaxSlot);
      ShadowSlotIsLight: assert (op != OpShadow || (slot != 0 && slot <= MaxSlot));
      // Table 3: the version without normalization has no positional light.
      NoPositionalWithoutNormalization: assert (!((op == OpDefine || op == OpRedefine) && Normalize == 0)
                                                || cmd_i[BLKind +: 2] != LKindPositional);
    end
  end
`endif
endmodule

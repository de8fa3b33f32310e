// proof_link.vh: the word of the inter-chip link (proof_link_tx.sv, proof_link_rx.sv) as
// localparam items of a parameter port list, included after proof_profile.vh (its bus offsets)
// and a comma. What crosses a chip boundary of a fully pipelined pipeline is what the
// processors after it read and what the end of the stage takes (docs/rtl.md "The inter-chip
// link"; every read of proof_pipelined_processor.sv and proof_pipeline.sv's end):
//   op, new pixel                         BOp .. BFlags      in_op, in_pixel; the end's OpSurface
//   slot, light kind, half, opens         BSlot .. BOpens    in_mine, the light registers, the counter
//   the light's intensity I               BLInt              the light registers
//   k_d, k_s; N (or L, P_p), P (or H, E), m, tag, I_in     BCoef + 3 CoefW .. BInt + 3 IntW
// Not sent, restored as 0: new scanline and new frame (no processor reads them, the end of the
// stage puts out intensity and tag only), the load flags past the paper (BSpot, BAtten,
// BViewer: the fully pipelined processor has the paper's light model only), k_a (read by
// processor 0 alone, which is on the first chip: proof_link_rx checks that it feeds no ambient
// processor), and BEye, BEyeOn, BFactor (0 from the decoder, passed unchanged by every pipelined
// processor). The valid bit is not sent either: an invalid cycle goes as op 0, which no command
// has (the decoder's OpcodeValid), so valid = (op != 0) at the receiver.
// The spans of the bus, LSB first, each [lo, lo + width).
localparam integer LSpan0   = BOp,
localparam integer LWidth0  = BFlags + 1 - BOp,
localparam integer LSpan1   = BSlot,
localparam integer LWidth1  = BOpens + 1 - BSlot,
localparam integer LSpan2   = BLInt,
localparam integer LWidth2  = 3 * LightW,
localparam integer LSpan3   = BCoef + 3 * CoefW,
localparam integer LWidth3  = BInt + 3 * IntW - (BCoef + 3 * CoefW),
localparam integer LinkBits = LWidth0 + LWidth1 + LWidth2 + LWidth3,
// Two bits a pin a cycle (DDR: ODDRX1F / IDDRX1F at the core clock).
localparam integer LinkPins = (LinkBits + 1) / 2

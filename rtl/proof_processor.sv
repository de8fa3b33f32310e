// proof_processor: one shading processor (sections 3.1-3.3, Figures 1 and 2;
// crates/shading/src/processor.rs). Equation (5), I_out = I_in + k I (N.A)^x, with the
// instantiations of Table 2 for its role: processor 0 ambient (and, in the version including
// normalization, N := N / |N| for everyone downstream), processor 2l-1 diffuse and 2l specular of
// light slot l. A multi-cycle processor: it takes one command, works on it for exactly the cycles
// Table 4 gives (profile [timing]; docs/rtl.md maps each step to a cycle), and offers the result
// to the next processor. The steps of one surface, each one register stage deep:
//   PREP  k.I per channel; P_p - P and E + (P_p - P) (vector adder)     every surface
//   NDOT, NLUT, NMUL  the 1/sqrt unit normalizes a vector               N, or P_p - P, or E+..
//   HADD  E + (P_p - P)/|P_p - P| (half vector, interpretation 8)        positional, half only
//         (LightModel = 0); with LightModel = 1, NMUL of P_p - P forms it (HADD merged, so that
//         the spot's SCALE fits the 13 cycles: docs/rtl-lightmodel.md); a second NDOT NLUT NMUL follows
//   DOT   N.A clamped and rounded                                        diffuse, specular
//   PLUT  the log table's lookup (version without normalization only)  specular
//   PLOG, PMUL, PEXP  the exponent unit: (N.A)^m                         specular
//   TERM  k I (N.A)^x rounded, added to I_in, saturated; offered on the output
// The cycles left over after TERM is reached are waits, so that the cycle count is Table 4's.
// Past the paper (docs/shading.md, docs/rtl.md "Past the paper's light model"), normalizing
// version only: processor 0 with a local viewer normalizes E = eye - P after N (a second NDOT
// NLUT NMUL) and hands E on; a directional specular processor then normalizes L + E; a diffuse
// processor of a spot light or an attenuated light runs
//   PREP(NDOT) NLUT NMUL SDOT SLOG+ADIST SMUL+APOLY SEXP+APOLY ARCP DOT SCALE SCALED TERM
// (12 steps: k I is formed on the channels NLUT and SLOG leave free) and hands the light factor
// f on; its specular processor scales (N.H)^m by f in SCALE before TERM. All of it only with
// LightModel = 1: LightModel = 0 is the paper's light model, without that hardware (a load of
// a spot light, attenuation or a local viewer is refused: NoFactorWithoutLightModel).
// The profile (widths, tables, Table 4 cycles) and the command bus layout come from the one
// generated include proof_profile.vh (`proof tables`, crates/rtl-cosim tables.rs).
module proof_processor #(
  parameter integer Index      = 0,
  parameter integer Normalize  = 0,
  // 0: the three table interpolations (NLUT, PLOG, PEXP) use the shared bank, as the paper's
  // multi-cycle processor; 1: each has a multiplier of its own, which takes the paths from a
  // lookup through a shared multiplier into another step's consumer (paths no step takes) off
  // the timing (docs/rtl.md, "Chips for real time"). Same products, same steps, same cycles.
  parameter integer LookupMuls = 0,
  // 0: the paper's light model (section 3.3, Table 2): no light factor path, reciprocal unit,
  // ADIST or local viewer, and HADD a step of its own; 1: past the paper's light model (spot
  // cones, distance attenuation, a local viewer; version including normalization only).
  // docs/rtl-lightmodel.md.
  parameter integer LightModel = 1,
  `include "proof_profile.vh"
) (
  input  logic               clk_i,
  input  logic               rst_ni,
  input  logic               in_valid_i,
  output logic               in_ready_o,
  input  logic [BusBits-1:0] in_bus_i,
  output logic               out_valid_o,
  input  logic               out_ready_i,
  output logic [BusBits-1:0] out_bus_o,
  // in_ready_o = idle_o || (out_valid_o && out_ready_i): idle_o and out_valid_o are registered
  // state, so a pipeline can compute every processor's ready at once (proof_pipeline.sv).
  output logic               idle_o
);
  // ---- Role and slot of this processor (section 3.2).
  localparam [1:0] RoleAmbient = 2'd0, RoleDiffuse = 2'd1, RoleSpecular = 2'd2;
  localparam [1:0] Role = (Index == 0) ? RoleAmbient : ((Index % 2 == 1) ? RoleDiffuse : RoleSpecular);
  localparam integer SlotIndex = (Index + 1) / 2;
  localparam [SlotBits-1:0] Slot = SlotIndex[SlotBits-1:0];
  // The cycle counter: 8 bits hold every cost of a valid profile (Profile::validate bounds
  // [timing]; g_cost_check below checks it).
  localparam integer CountBits = 8;
  function automatic integer max9(input integer a, input integer b, input integer c,
                                  input integer d, input integer e, input integer f,
                                  input integer g, input integer h, input integer i);
    integer m;
    m = a;
    if (b > m) m = b;
    if (c > m) m = c;
    if (d > m) m = d;
    if (e > m) m = e;
    if (f > m) m = f;
    if (g > m) m = g;
    if (h > m) m = h;
    if (i > m) m = i;
    max9 = m;
  endfunction
  // k I (N.A)^x has CoefBits + LightBits + DotBits fraction bits; the bus has IntensityBits.
  localparam integer TermShift = CoefBits + LightBits + DotBits - IntensityBits;
  localparam [DotBits:0] DotOne = {1'b1, {DotBits{1'b0}}};
  // Past the paper's light model in this build (LightModel): every condition, step and enable of
  // its paths is ANDed with it, and the bus fields only it uses are cut to 0 (BusKeep), so that
  // synthesis removes them where it is 0.
  localparam bit PastLights = (Normalize != 0) && (LightModel != 0);
  function automatic [BusBits-1:0] field_mask(input integer at, input integer width);
    field_mask = (({{(BusBits-1){1'b0}}, 1'b1} << width) - 1'b1) << at;
  endfunction
  localparam [BusBits-1:0] PastFields = field_mask(BSpot, 1) | field_mask(BAtten, 1) |
      field_mask(BViewer, 1) | field_mask(BEye, 3 * VecW) | field_mask(BEyeOn, 1) |
      field_mask(BFactor, DotW);
  localparam [BusBits-1:0] BusKeep = PastLights ? {BusBits{1'b1}} : ~PastFields;

  // ---- The multiplier bank (the paper's multi-cycle processor): three signed MulBits x
  // MulBits multipliers, one per channel, shared by all steps; each step drives them with its
  // operands (below) and takes their products in the same cycle. MulBits is the widest operand
  // of any step, each as a signed number: k and I (PREP), vector components (NDOT, NMUL, DOT),
  // table slopes and 1/sqrt values (NLUT, NMUL, PLOG, PEXP), m (PMUL), k I below 1.0 and
  // (N.A)^x (TERM). Paper profile: 17 bits, one SB_MAC16 each on the UP5K.
  localparam integer KiLow = CoefBits + LightBits;   // k I <= 1.0 = 2^KiLow
  localparam integer MulKI   = ((CoefW > LightW) ? CoefW : LightW) + 1;
  localparam integer MulVec  = (VecW > TableFracBits + 2) ? VecW : TableFracBits + 2;
  localparam integer MulTerm = (KiLow + 1 > DotBits + 2) ? KiLow + 1 : DotBits + 2;
  localparam integer Mul1    = (MulKI > MulVec) ? MulKI : MulVec;
  localparam integer Mul2    = (MulTerm > ExpBits + 1) ? MulTerm : ExpBits + 1;
  // Past the paper: an attenuation coefficient (unsigned) times a distance (APOLY).
  localparam integer Mul3    = (PastLights && AttW + 1 > Mul2) ? AttW + 1 : Mul2;
  localparam integer MulBits = (Mul1 > Mul3) ? Mul1 : Mul3;
  localparam integer MulProdBits = 2 * MulBits;
  // The version without normalization's ambient processor needs k I only: one channel, one
  // channel a cycle over PREP's first three cycles (Table 4 gives it 4: TERM is the 4th).
  localparam integer SerialKi = (Role == RoleAmbient && Normalize == 0 && CyclesAmbient >= 4) ? 1 : 0;
  localparam integer Channels = (SerialKi != 0) ? 1 : 3;
  localparam [CountBits-1:0] KiLast = 3;   // the last cycle of serial k I
  // The version without normalization has only directional lights (Table 3): its specular
  // term's 6 steps leave one of Table 4's 7 cycles for the log lookup's own step PLUT, which
  // takes the lookup off the multiplier's timing path (docs/rtl.md, Synthesis).
  localparam integer LogStep = (Normalize == 0 && CyclesDirSpecular >= 7) ? 1 : 0;

  // The step of the command in hand (docs/rtl.md "The processor, cycle by cycle"); StDone: no
  // step left, waiting for the last cycle or for the next processor to take the result.
  typedef enum logic [4:0] {
    StPrep, StNdot, StNlut, StNmul, StDot, StPlog, StPmul, StPexp, StTerm, StDone, StPlut,
    // Past the paper: the light factor's steps (diffuse) and its scaling (both of a pair).
    StSdot, StSlog, StSmul, StSexp, StArcp, StScale, StScaled,
    // The paper's light model: the half vector's sum a step of its own (LightModel = 0).
    StHadd
  } step_e;

  // ---- Input fields (past the paper's fields cut to 0 where LightModel = 0).
  logic [BusBits-1:0]  in_bus;
  assign in_bus = in_bus_i & BusKeep;
  logic [2:0]          in_op;
  logic                in_pixel, in_mine, in_load;
  logic [SlotBits-1:0] in_slot;
  logic [1:0]          in_lkind;
  assign in_op    = in_bus[BOp +: 3];
  assign in_pixel = in_bus[BFlags];
  assign in_slot  = in_bus[BSlot +: SlotBits];
  assign in_lkind = in_bus[BLKind +: 2];
  // Past the paper: what a load carries beyond Table 2, and whether a surface brings E.
  logic in_spot, in_atten, in_viewer, in_eye_on;
  assign in_spot   = in_bus[BSpot];
  assign in_atten  = in_bus[BAtten];
  assign in_viewer = in_bus[BViewer];
  assign in_eye_on = in_bus[BEyeOn];
  assign in_mine  = (in_slot == Slot);
  assign in_load  = (in_op == OpDefine) || (in_op == OpRedefine);

  // ---- Handshake and sequencing state.
  logic                 busy_q, busy_d;
  logic [CountBits-1:0] count_q, count_d;   // the cycle of the command in hand, 1..cost_q
  logic [CountBits-1:0] cost_q, cost_d;     // its Table 4 cycles
  step_e                step_q, step_d;
  logic                 second_q, second_d; // second normalization of the half vector
  logic                 loaded_q, loaded_d; // the slot holds a light (loading mode)
  logic [BusBits-1:0]   bus_q;
  logic waiting, out_fire, accept;
  assign waiting     = (step_q == StTerm) || (step_q == StDone);
  assign out_valid_o = busy_q && (count_q == cost_q) && waiting;
  assign out_fire    = out_valid_o && out_ready_i;
  assign in_ready_o  = !busy_q || out_fire;
  assign idle_o      = !busy_q;
  assign accept      = in_valid_i && in_ready_o;

  // ---- Light registers (loading mode): constant during pixel mode.
  logic [1:0]           lkind_q;
  logic                 lhalf_q;
  logic [3*LightW-1:0]  lint_q;
  logic [3*VecW-1:0]    lvec_a_q, lvec_b_q;
  // Past the paper: the cone (D, s, cos c), the attenuation (k_c, k_l, k_q), the viewer flag.
  logic                 lspot_q, latten_q, lviewer_q;
  logic [3*VecW-1:0]    ldir_q;
  logic [ExpBits-1:0]   lsexp_q;
  logic [DotW-1:0]      lcut_q;
  logic [3*AttW-1:0]    latt_q;

  // ---- Shadow counter (section 3.3): ambient has none (its lit is always 1).
  logic lit;
  generate
    if (Role == RoleAmbient) begin : g_no_counter
      assign lit = 1'b1;
      logic unused_pixel;
      assign unused_pixel = in_pixel;  // new pixel resets counters; processor 0 has none
    end else begin : g_counter
      proof_shadow_counter #(.Bits(CounterBits)) u_counter (
        .clk_i, .rst_ni,
        .clear_i(accept && in_pixel),
        .count_i(accept && (in_op == OpShadow) && in_mine),
        .opens_i(in_bus[BOpens]),
        .lit_o(lit)
      );
    end
  endgenerate

  // ---- Table 4: the cycles of the accepted command in this processor.
  logic works;
  assign works = (Role == RoleAmbient && Normalize != 0) || loaded_q;
  // The data words this processor takes from a load (Table 2; crates/timing cycles.rs):
  // ambient I_a (3); diffuse I, L or I, P_p (6); specular I, H (6) or I, P_p, E (9); each
  // timing.load_word cycles.
  // Past the paper (crates/timing cycles.rs load_words): the eye point 3 more (ambient), a cone
  // 5 (D, s, cos c) and attenuation 3 (k_c, k_l, k_q) more (diffuse).
  localparam integer Load3 = 3 * CyclesLoadWord, Load6 = 6 * CyclesLoadWord,
                     Load9 = 9 * CyclesLoadWord, Load11 = 11 * CyclesLoadWord,
                     Load14 = 14 * CyclesLoadWord;
  localparam [CountBits-1:0] CostPass = CyclesPass[CountBits-1:0],
      CostShadow = CyclesShadow[CountBits-1:0], CostLoad3 = Load3[CountBits-1:0],
      CostLoad6 = Load6[CountBits-1:0], CostLoad9 = Load9[CountBits-1:0],
      CostLoad11 = Load11[CountBits-1:0], CostLoad14 = Load14[CountBits-1:0],
      CostSpotDiffuse = CyclesSpotDiffuse[CountBits-1:0],
      CostSpotSpecular = CyclesSpotSpecular[CountBits-1:0],
      CostAmbientViewer = CyclesAmbientViewer[CountBits-1:0],
      CostDirSpecularViewer = CyclesDirSpecularViewer[CountBits-1:0],
      CostDelete = CyclesLoadWord[CountBits-1:0],
      CostAmbient = CyclesAmbient[CountBits-1:0],
      CostAmbientNormalize = CyclesAmbientNormalize[CountBits-1:0],
      CostDirDiffuse = CyclesDirDiffuse[CountBits-1:0],
      CostDirSpecular = CyclesDirSpecular[CountBits-1:0],
      CostPosDiffuse = CyclesPosDiffuse[CountBits-1:0],
      CostPosSpecular = CyclesPosSpecular[CountBits-1:0];
  // Handing any command into a diffuse processor (the first of a light's pair) takes
  // timing.handover cycles more: Table 5's one extra cycle per light (docs/timing.md).
  localparam integer HandoverInt = (Role == RoleDiffuse) ? CyclesHandover : 0;
  localparam [CountBits-1:0] CostHandover = HandoverInt[CountBits-1:0];
  // Every cost fits the cycle counter (Profile::validate bounds [timing] so that it does; this
  // checks the RTL's side at elaboration): the largest is the hand-over plus the largest work.
  localparam integer MaxWork = max9(CyclesPass, CyclesShadow, Load14, CyclesAmbient,
      CyclesAmbientNormalize, CyclesDirDiffuse, CyclesDirSpecular, CyclesPosDiffuse,
      max9(CyclesPosSpecular, CyclesSpotDiffuse, CyclesSpotSpecular, CyclesAmbientViewer,
           CyclesDirSpecularViewer, 0, 0, 0, 0));
  localparam integer MaxCost = HandoverInt + MaxWork;
  if (MaxCost >= (1 << CountBits) || CyclesPass < 1 || CyclesShadow < 1 || CyclesLoadWord < 1)
  begin : g_cost_check
    $fatal(1, "processor %0d: Table 4 cost %0d does not fit CountBits = %0d (or a cost is 0)",
           Index, MaxCost, CountBits);
  end
  logic [CountBits-1:0] in_cost, work;   // the accepted command's cycles
  assign in_cost = CostHandover + work;
  always_comb begin
    work = CostPass;
    unique case (in_op)
      OpDefine, OpRedefine:
        if (in_mine) begin
          if (Role == RoleAmbient)
            work = in_viewer ? CostLoad6 : CostLoad3;
          else if (Role == RoleSpecular)
            work = (in_lkind == LKindPositional) ? CostLoad9 : CostLoad6;
          else if (in_lkind == LKindPositional && in_spot)
            work = in_atten ? CostLoad14 : CostLoad11;
          else if (in_lkind == LKindPositional && in_atten)
            work = CostLoad9;
          else
            work = CostLoad6;
        end
      OpDelete:
        if (in_mine) work = CostDelete;
      OpShadow:
        work = CostShadow;
      OpSurface:
        // Processor 0 costs its Table 4 cycles whether or not slot 0 holds a light; a light
        // processor of an empty slot passes I_in on.
        // Past the paper: a local viewer (processor 0, and each directional specular processor
        // by the surface's E), a light factor (both processors of the pair).
        if (Role == RoleAmbient)
          work = (Normalize == 0) ? CostAmbient :
                 (loaded_q && lviewer_q) ? CostAmbientViewer : CostAmbientNormalize;
        else if (loaded_q && lkind_q == LKindDirectional)
          work = (Role == RoleDiffuse) ? CostDirDiffuse :
                 (Normalize != 0 && in_eye_on) ? CostDirSpecularViewer : CostDirSpecular;
        else if (loaded_q && has_factor)
          work = (Role == RoleDiffuse) ? CostSpotDiffuse : CostSpotSpecular;
        else if (loaded_q)
          work = (Role == RoleDiffuse) ? CostPosDiffuse : CostPosSpecular;
      default: ;
    endcase
  end

  // ---- The step after step_q for a surface.
  // Table 3: only the version including normalization has positional lights (and a 1/sqrt unit).
  logic positional;
  assign positional = (Normalize != 0) && (lkind_q == LKindPositional);
  // Past the paper: the light has a factor f (a spot cone or attenuation); the diffuse
  // processor computes it (the factor path), the specular one scales by it.
  logic has_factor, factor_path, viewer_on, eye_on;
  assign has_factor  = PastLights && positional && (lspot_q || latten_q);
  assign factor_path = (Role == RoleDiffuse) && has_factor;
  assign viewer_on   = PastLights && (Role == RoleAmbient) && loaded_q && lviewer_q;
  assign eye_on      = PastLights && bus_q[BEyeOn];   // the surface brings E
  // A second normalization follows the first: E (processor 0), or the half vector; the
  // paper's light model forms the half vector's sum in HADD (hadd), past it in NMUL (again).
  logic again, hadd;
  assign again = !second_q && (viewer_on || (PastLights && Role == RoleSpecular && positional && lhalf_q));
  assign hadd  = !PastLights && !second_q && Role == RoleSpecular && positional && lhalf_q;
  step_e step_next;
  always_comb begin
    step_next = step_q;
    unique case (step_q)
      StPrep: step_next = (SerialKi != 0 && count_q != KiLast) ? StPrep :
                          factor_path ? StNlut :   // PREP was NDOT
                          ((Role == RoleAmbient) ? (Normalize != 0) :
                           (positional || (Role == RoleSpecular && eye_on))) ? StNdot :
                          (Role == RoleAmbient) ? StTerm : StDot;
      StNdot: step_next = StNlut;
      StNlut: step_next = StNmul;
      StNmul: step_next = again ? StNdot : hadd ? StHadd : (Role == RoleAmbient) ? StTerm :
                          factor_path ? StSdot : StDot;
      StHadd: step_next = StNdot;
      StSdot: step_next = StSlog;
      StSlog: step_next = StSmul;
      StSmul: step_next = StSexp;
      StSexp: step_next = StArcp;
      StArcp: step_next = StDot;
      StDot:  step_next = (Role == RoleDiffuse) ? (factor_path ? StScale : StTerm) :
                          (LogStep != 0) ? StPlut : StPlog;
      StPlut: step_next = StPlog;
      StPlog: step_next = StPmul;
      StPmul: step_next = StPexp;
      StPexp: step_next = has_factor ? StScale : StTerm;
      StScale: step_next = factor_path ? StScaled : StTerm;
      StScaled: step_next = StTerm;
      default: ;
    endcase
  end

  // ---- The sequencer: next state, defaults first; a command is taken in the cycle the last
  // one's result is (the systolic hand-over).
  always_comb begin
    busy_d   = busy_q;
    count_d  = count_q;
    cost_d   = cost_q;
    step_d   = step_q;
    second_d = second_q;
    loaded_d = loaded_q;
    if (accept) begin
      busy_d   = 1'b1;
      count_d  = {{(CountBits-1){1'b0}}, 1'b1};
      cost_d   = in_cost;
      second_d = 1'b0;
      step_d   = ((in_op == OpSurface) && works) ? StPrep : StDone;
      if (in_mine && in_load)           loaded_d = 1'b1;
      if (in_mine && in_op == OpDelete) loaded_d = 1'b0;
    end else begin
      if (out_fire) busy_d = 1'b0;
      if (busy_q && count_q != cost_q) count_d = count_q + 1'b1;
      if (busy_q) step_d = step_next;
      if (step_q == StNmul && again) second_d = 1'b1;
      if (step_q == StHadd) second_d = 1'b1;
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q   <= 1'b0;
      count_q  <= {CountBits{1'b0}};
      cost_q   <= {CountBits{1'b0}};
      step_q   <= StDone;
      second_q <= 1'b0;
      loaded_q <= 1'b0;
    end else begin
      busy_q   <= busy_d;
      count_q  <= count_d;
      cost_q   <= cost_d;
      step_q   <= step_d;
      second_q <= second_d;
      loaded_q <= loaded_d;
    end
  end

  // Loaded data and the accepted command: no reset needed (guarded by loaded_q / busy_q).
  always_ff @(posedge clk_i) begin
    if (accept) bus_q <= in_bus;
    if (accept && in_mine && in_load) begin
      lkind_q  <= in_lkind;
      lhalf_q  <= in_bus[BHalf];
      lint_q   <= in_bus[BLInt +: 3*LightW];
      lvec_a_q <= in_bus[BVecA +: 3*VecW];
      lvec_b_q <= in_bus[BVecB +: 3*VecW];
      lspot_q   <= in_spot && (in_lkind == LKindPositional);
      latten_q  <= in_atten && (in_lkind == LKindPositional);
      lviewer_q <= in_viewer && (in_lkind == LKindAmbient);
      ldir_q    <= in_bus[BLDir +: 3*VecW];
      lsexp_q   <= in_bus[BLSpotExp +: ExpBits];
      lcut_q    <= in_bus[BLCutoff +: DotW];
      latt_q    <= in_bus[BLAtt +: 3*AttW];
    end
  end

  // ---- Datapath.
  wire [3*VecW-1:0] normal = bus_q[BVecA +: 3*VecW];
  wire [3*VecW-1:0] point  = bus_q[BVecB +: 3*VecW];
  wire [3*CoefW-1:0] coef  = bus_q[BCoef + 3 * CoefW * Role +: 3*CoefW];

  logic  [3*MulBits-1:0]     mul_a, mul_b;
  wire [3*MulProdBits-1:0] mul_p;
  genvar g;
  generate
    for (g = 0; g < 3; g = g + 1) begin : g_bank
      if (g < Channels) begin : g_mul
        assign mul_p[g*MulProdBits +: MulProdBits] =
            $signed(mul_a[g*MulBits +: MulBits]) * $signed(mul_b[g*MulBits +: MulBits]);
      end else begin : g_none
        assign mul_p[g*MulProdBits +: MulProdBits] = {MulProdBits{1'b0}};
        wire unused_operands = ^{mul_a[g*MulBits +: MulBits], mul_b[g*MulBits +: MulBits]};
      end
    end
  endgenerate

  // PREP: the vector adder, saturating (Vector::sat_sub / sat_add).
  localparam signed [VecW:0] VecMax = (1 <<< (VecW - 1)) - 1;
  localparam signed [VecW:0] VecMin = -(1 <<< (VecW - 1));
  function automatic [VecW-1:0] sat_vec(input signed [VecW:0] x);
    sat_vec = (x > VecMax) ? VecMax[VecW-1:0] : (x < VecMin) ? VecMin[VecW-1:0] : x[VecW-1:0];
  endfunction
  logic [3*(KiLow+1)-1:0] ki_q;   // k I per channel, exact (<= 2^KiLow)
  logic [3*VecW-1:0]  xvec_q;   // the vector the 1/sqrt unit normalizes
  logic [3*VecW-1:0]  nvec_q;   // its normalized result
  logic [DotBits:0]   dot_q;    // N.A
  logic [DotBits:0]   pow_q;    // (N.A)^m
  wire [DotBits:0]  dot_d, pow_d;
  wire [3*VecW-1:0] normalized;  // the 1/sqrt unit's result, during NMUL
  logic [3*VecW-1:0] to_light, eye_plus;   // P_p - P, E + (P_p - P)
  logic [3*VecW-1:0] half_sum;             // E + normalized (P_p - P), during NMUL (LightModel 1)
  logic [3*VecW-1:0] hadd_sum;             // E + nvec_q, in HADD (LightModel 0)
  // Past the paper: E is the surface's (a local viewer) or the loaded one; eye - P (processor
  // 0, the eye point loaded with the ambient light) and L + E (a directional specular).
  logic [3*VecW-1:0] eye, eye_minus_p, light_plus_eye;
  logic [3*VecW-1:0] evec_q;   // processor 0: the normalized E
  assign eye = eye_on ? bus_q[BEye +: 3*VecW] : lvec_b_q;
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      to_light[c*VecW +: VecW] = sat_vec($signed(lvec_a_q[c*VecW +: VecW]) - $signed(point[c*VecW +: VecW]));
      eye_plus[c*VecW +: VecW] = sat_vec($signed(eye[c*VecW +: VecW]) + $signed(to_light[c*VecW +: VecW]));
      half_sum[c*VecW +: VecW] = sat_vec($signed(eye[c*VecW +: VecW]) + $signed(normalized[c*VecW +: VecW]));
      hadd_sum[c*VecW +: VecW] = sat_vec($signed(lvec_b_q[c*VecW +: VecW]) + $signed(nvec_q[c*VecW +: VecW]));
      eye_minus_p[c*VecW +: VecW] = sat_vec($signed(lvec_b_q[c*VecW +: VecW]) - $signed(point[c*VecW +: VecW]));
      light_plus_eye[c*VecW +: VecW] = sat_vec($signed(lvec_a_q[c*VecW +: VecW]) + $signed(eye[c*VecW +: VecW]));
    end
  end

  // The 1/sqrt unit (NDOT, NLUT, NMUL) and its bank operands.
  wire [3*MulBits-1:0] ndot_a, nmul_b;
  wire [MulBits-1:0]   nlut_a, nlut_b;
  // Past the paper: ADIST's operands and |P_p - P|; the factor path's PREP squares P_p - P
  // straight from the vector adder (its NDOT).
  wire [MulBits-1:0]   dist_a, dist_b;
  wire [VecW-1:0]      length;
  wire                 length_sat;
  wire [3*VecW-1:0]    rsqrt_vec = (factor_path && step_q == StPrep) ? to_light : xvec_q;
  // The table interpolations' products: the bank's channel (LookupMuls = 0) or their own.
  wire [MulBits-1:0]     plog_a, plog_b, pexp_a, pexp_b;
  wire [MulProdBits-1:0] nlut_p, plog_p, pexp_p;
  if (LookupMuls != 0) begin : g_lookup_muls
    assign nlut_p = $signed(nlut_a) * $signed(nlut_b);
    assign plog_p = $signed(plog_a) * $signed(plog_b);
    assign pexp_p = $signed(pexp_a) * $signed(pexp_b);
  end else begin : g_shared_lookups
    assign nlut_p = mul_p[2*MulProdBits +: MulProdBits];
    assign plog_p = mul_p[1*MulProdBits +: MulProdBits];
    assign pexp_p = mul_p[0 +: MulProdBits];
  end
  generate
    if (Normalize != 0) begin : g_rsqrt
      proof_rsqrt #(.VecBits(VecW), .VecFracBits(VecFracBits), .IndexBits(RsqrtIndexBits),
                    .TableFracBits(TableFracBits), .Interpolation(Interpolation),
                    .MulBits(MulBits), .EvenFile(RsqrtEvenFile), .OddFile(RsqrtOddFile)) u_rsqrt (
        .clk_i, .ndot_i(step_q == StNdot || (factor_path && step_q == StPrep)),
        .nlut_i(step_q == StNlut), .nmul_i(step_q == StNmul),
        .vec_i(rsqrt_vec), .ndot_a_o(ndot_a), .nlut_a_o(nlut_a), .nlut_b_o(nlut_b),
        .nmul_b_o(nmul_b), .product_i(mul_p), .interp_i(nlut_p), .vec_o(normalized),
        .dist_a_o(dist_a), .dist_b_o(dist_b), .dist_product_i(mul_p[0 +: MulProdBits]),
        .length_o(length), .length_sat_o(length_sat)
      );
    end else begin : g_no_rsqrt
      assign normalized = {(3*VecW){1'b0}};
      assign ndot_a = {(3*MulBits){1'b0}};
      assign nmul_b = {(3*MulBits){1'b0}};
      assign nlut_a = {MulBits{1'b0}};
      assign nlut_b = {MulBits{1'b0}};
      assign dist_a = {MulBits{1'b0}};
      assign dist_b = {MulBits{1'b0}};
      assign length = {VecW{1'b0}};
      assign length_sat = 1'b0;
      wire unused_xvec = ^{rsqrt_vec, nlut_p};  // kept for one datapath text; removed by synthesis
    end
  endgenerate

  // DOT: N.A with the light vector of the role (Table 2).
  // A directional specular with a local viewer uses its normalized L + E (past the paper).
  wire [3*VecW-1:0] light_vec = ((lkind_q == LKindDirectional && !(Role == RoleSpecular && eye_on))
                                 || Normalize == 0) ?
                                ((Role == RoleDiffuse) ? lvec_a_q : lvec_b_q) : nvec_q;
  proof_dot #(.VecBits(VecW), .VecFracBits(VecFracBits), .DotBits(DotBits),
              .ProdBits(MulProdBits)) u_dot (
    .product_i(mul_p), .dot_o(dot_d)
  );

  // The exponent unit (PLOG, PMUL, PEXP) and its bank operands: (N.A)^m (specular) or, past
  // the paper, the spot's (-L.D)^s (diffuse: SLOG, SMUL, SEXP).
  wire [2*MulBits-1:0] pmul_a, pmul_b;
  logic [DotBits:0]    cone_q;    // -L.D clamped and rounded (SDOT)
  logic                below_q;   // -L.D < cos c: outside the cone
  wire [DotBits:0]     pow_in = (Role == RoleDiffuse) ? cone_q : dot_q;
  wire [ExpBits-1:0]   pow_m  = (Role == RoleDiffuse) ? lsexp_q : bus_q[BM +: ExpBits];
  proof_exponent #(.DotBits(DotBits), .ExpBits(ExpBits), .LogIndexBits(LogIndexBits),
                   .ExpIndexBits(ExpIndexBits), .TableFracBits(TableFracBits),
                   .Interpolation(Interpolation), .MulBits(MulBits), .LogStep(LogStep),
                   .LogFile(LogFile), .ExpFile(ExpFile)) u_exponent (
    .clk_i, .plut_i(step_q == StPlut), .plog_i(step_q == StPlog || (PastLights && step_q == StSlog)),
    .pmul_i(step_q == StPmul || (PastLights && step_q == StSmul)), .dot_i(pow_in),
    .m_i(pow_m), .plog_a_o(plog_a), .plog_b_o(plog_b), .pmul_a_o(pmul_a),
    .pmul_b_o(pmul_b), .pexp_a_o(pexp_a), .pexp_b_o(pexp_b),
    .product_i(mul_p[0 +: 2*MulProdBits]), .plog_product_i(plog_p), .pexp_product_i(pexp_p),
    .pow_o(pow_d)
  );

  // ---- Past the paper: the attenuation (ADIST, APOLY, ARCP) and the factor's products.
  localparam integer AttMaxInt = (1 << AttW) - 1;
  localparam [AttW+1:0] AttMax = AttMaxInt[AttW+1:0];
  // (k d) 2^-VecFracBits rounded half up and cut at the format's largest value (APOLY:
  // AttenuationUnit::denominator); the product is >= 0.
  localparam [MulProdBits-1:0] VecHalf = {{(MulProdBits-1){1'b0}}, 1'b1} << (VecFracBits - 1);
  localparam [MulProdBits-1:0] DotHalf = {{(MulProdBits-1){1'b0}}, 1'b1} << (DotBits - 1);
  localparam [MulProdBits-1:0] AttMaxProd = {{(MulProdBits-AttW){1'b0}}, {AttW{1'b1}}};
  function automatic [AttW-1:0] att_cut(input [MulProdBits-1:0] p);
    logic [MulProdBits-1:0] r;
    r = (p + VecHalf) >> VecFracBits;
    att_cut = (r > AttMaxProd) ? AttMax[AttW-1:0] : r[AttW-1:0];
  endfunction
  // a b 2^-DotBits rounded half up (Dot::scale), both in [0, 1.0]: the product on channel 0.
  wire [MulProdBits-1:0] scale_wide = (mul_p[0 +: MulProdBits] + DotHalf) >> DotBits;
  wire [DotBits:0]       scale_d    = scale_wide[DotBits:0];
  wire unused_scale_high = ^scale_wide[MulProdBits-1:DotBits+1];
  function automatic [MulBits-1:0] zext_dot(input [DotBits:0] x);
    zext_dot = {{(MulBits-DotBits-1){1'b0}}, x};
  endfunction
  function automatic [MulBits-1:0] zext_att(input [AttW-1:0] x);
    zext_att = {{(MulBits-AttW){1'b0}}, x};
  endfunction
  logic [VecW-1:0]   dist_q;    // d = |P_p - P| (ADIST)
  logic [AttW-1:0]   kqd_q;     // k_q d (APOLY, in SMUL)
  logic [AttW-1:0]   q_q;       // q = k_c + k_l d + k_q d^2 (APOLY, in SEXP)
  logic [DotBits:0]  att_q;     // 1/q (ARCP)
  logic [DotBits:0]  f_q;       // the light factor f (diffuse: SCALE)
  logic [DotBits:0]  scaled_q;  // d f (diffuse: SCALED) or (N.H)^m f (specular: SCALE)
  wire [AttW-1:0] k_c = latt_q[0 +: AttW], k_l = latt_q[AttW +: AttW], k_q = latt_q[2*AttW +: AttW];
  logic [AttW+1:0] q_sum;
  always_comb q_sum = {2'b0, k_c} + {2'b0, att_cut(mul_p[2*MulProdBits +: MulProdBits])}
                      + {2'b0, att_cut(mul_p[1*MulProdBits +: MulProdBits])};
  wire [AttW-1:0] q_d = (q_sum > AttMax) ? AttMax[AttW-1:0] : q_sum[AttW-1:0];
  wire [MulBits-1:0]     arcp_a, arcp_b;
  wire [MulProdBits-1:0] arcp_p;
  wire [DotBits:0]       att_d;
  if (LookupMuls != 0) begin : g_arcp_mul
    assign arcp_p = $signed(arcp_a) * $signed(arcp_b);
  end else begin : g_arcp_shared
    assign arcp_p = mul_p[2*MulProdBits +: MulProdBits];
  end
  if (PastLights) begin : g_recip
    proof_recip #(.AttBits(AttW), .AttFracBits(AttFracBits), .DotBits(DotBits),
                  .IndexBits(RsqrtIndexBits), .TableFracBits(TableFracBits),
                  .Interpolation(Interpolation), .MulBits(MulBits), .File(RecipFile)) u_recip (
      .clk_i, .arcp_i(step_q == StArcp), .q_i(q_q), .interp_a_o(arcp_a), .interp_b_o(arcp_b), .interp_i(arcp_p),
      .factor_o(att_d)
    );
  end else begin : g_no_recip   // the paper's light model: no reciprocal unit
    assign arcp_a = {MulBits{1'b0}};
    assign arcp_b = {MulBits{1'b0}};
    assign att_d  = {(DotBits+1){1'b0}};
    wire unused_recip = ^{q_q, arcp_p};
  end
  // f = spot att, or either alone (light_factor); the scaled (N.A)^x of TERM.
  wire [DotBits:0] f_d = (lspot_q && latten_q) ? scale_d :
                         lspot_q ? pow_q : att_q;
  wire [DotBits:0] factor_in = bus_q[BFactor +: DotW];   // specular: the pair's f

  // TERM's factor (N.A)^x: 1 (ambient), N.A (diffuse), (N.A)^m (specular); past the paper
  // scaled by the light factor f.
  wire [DotBits:0] dx = (Role == RoleAmbient) ? DotOne :
                        has_factor ? scaled_q : (Role == RoleDiffuse) ? dot_q : pow_q;

  // ---- The bank's operands, by step. Steps of other roles and versions are constant-folded
  // away (Role and Normalize are parameters); TERM is the default (it holds while waiting).
  // Serial k I: channel 0 takes channel count_q - 1 in PREP's cycles 1..3.
  wire [1:0] ki_channel = count_q[1:0] - 2'd1;
  function automatic [MulBits-1:0] sext_vec(input [VecW-1:0] x);
    sext_vec = {{(MulBits-VecW){x[VecW-1]}}, x};
  endfunction
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      mul_a[c*MulBits +: MulBits] = {{(MulBits-KiLow){1'b0}}, ki_q[c*(KiLow+1) +: KiLow]};
      mul_b[c*MulBits +: MulBits] = {{(MulBits-DotBits-1){1'b0}}, dx};
    end
    unique case (step_q)
      StPrep:
        if (factor_path) begin
          mul_a = ndot_a; mul_b = ndot_a;   // NDOT of P_p - P
        end else if (SerialKi != 0) begin
          mul_a[0 +: MulBits] = {{(MulBits-CoefW){1'b0}}, coef[ki_channel*CoefW +: CoefW]};
          mul_b[0 +: MulBits] = {{(MulBits-LightW){1'b0}}, lint_q[ki_channel*LightW +: LightW]};
        end else begin
          for (int c = 0; c < 3; c++) begin
            mul_a[c*MulBits +: MulBits] = {{(MulBits-CoefW){1'b0}}, coef[c*CoefW +: CoefW]};
            mul_b[c*MulBits +: MulBits] = {{(MulBits-LightW){1'b0}}, lint_q[c*LightW +: LightW]};
          end
        end
      StNdot: if (Normalize != 0) begin mul_a = ndot_a; mul_b = ndot_a; end
      StNlut: begin
        if (Normalize != 0 && LookupMuls == 0) begin mul_a[2*MulBits +: MulBits] = nlut_a; mul_b[2*MulBits +: MulBits] = nlut_b; end
        // The factor path: k I of channels 0 and 1 (PREP was NDOT).
        if (factor_path)
          for (int c = 0; c < 2; c++) begin
            mul_a[c*MulBits +: MulBits] = {{(MulBits-CoefW){1'b0}}, coef[c*CoefW +: CoefW]};
            mul_b[c*MulBits +: MulBits] = {{(MulBits-LightW){1'b0}}, lint_q[c*LightW +: LightW]};
          end
      end
      StNmul: if (Normalize != 0) begin mul_a = ndot_a; mul_b = nmul_b; end
      StDot:
        if (Role != RoleAmbient) begin
          for (int c = 0; c < 3; c++) begin
            mul_a[c*MulBits +: MulBits] = sext_vec(normal[c*VecW +: VecW]);
            mul_b[c*MulBits +: MulBits] = sext_vec(light_vec[c*VecW +: VecW]);
          end
        end
      StPlog: if (Role == RoleSpecular && LookupMuls == 0) begin mul_a[MulBits +: MulBits] = plog_a; mul_b[MulBits +: MulBits] = plog_b; end
      StPmul: if (Role == RoleSpecular) begin mul_a[0 +: 2*MulBits] = pmul_a; mul_b[0 +: 2*MulBits] = pmul_b; end
      StPexp: if (Role == RoleSpecular && LookupMuls == 0) begin mul_a[0 +: MulBits] = pexp_a; mul_b[0 +: MulBits] = pexp_b; end
      // Past the paper: the factor path (diffuse) and the factor's scaling (both).
      StSdot:   // -L.D as L.(-D): a component -(-2^(VecW-1)) still fits MulBits
        if (PastLights) for (int c = 0; c < 3; c++) begin
          mul_a[c*MulBits +: MulBits] = sext_vec(nvec_q[c*VecW +: VecW]);
          mul_b[c*MulBits +: MulBits] = -sext_vec(ldir_q[c*VecW +: VecW]);
        end
      StSlog: if (PastLights) begin   // SLOG (channel 1), ADIST (0), k I of channel 2
        if (LookupMuls == 0) begin mul_a[MulBits +: MulBits] = plog_a; mul_b[MulBits +: MulBits] = plog_b; end
        mul_a[0 +: MulBits] = dist_a; mul_b[0 +: MulBits] = dist_b;
        mul_a[2*MulBits +: MulBits] = {{(MulBits-CoefW){1'b0}}, coef[2*CoefW +: CoefW]};
        mul_b[2*MulBits +: MulBits] = {{(MulBits-LightW){1'b0}}, lint_q[2*LightW +: LightW]};
      end
      StSmul: if (PastLights) begin   // SMUL (channels 0, 1), k_q d (2)
        mul_a[0 +: 2*MulBits] = pmul_a; mul_b[0 +: 2*MulBits] = pmul_b;
        mul_a[2*MulBits +: MulBits] = zext_att(k_q);
        mul_b[2*MulBits +: MulBits] = sext_vec(dist_q);
      end
      StSexp: if (PastLights) begin   // SEXP (channel 0), (k_q d) d (1), k_l d (2)
        if (LookupMuls == 0) begin mul_a[0 +: MulBits] = pexp_a; mul_b[0 +: MulBits] = pexp_b; end
        mul_a[MulBits +: MulBits] = zext_att(kqd_q);
        mul_b[MulBits +: MulBits] = sext_vec(dist_q);
        mul_a[2*MulBits +: MulBits] = zext_att(k_l);
        mul_b[2*MulBits +: MulBits] = sext_vec(dist_q);
      end
      StArcp: if (PastLights && LookupMuls == 0) begin mul_a[2*MulBits +: MulBits] = arcp_a; mul_b[2*MulBits +: MulBits] = arcp_b; end
      StScale: if (PastLights) begin   // diffuse: spot att; specular: (N.H)^m f
        mul_a[0 +: MulBits] = zext_dot(pow_q);
        mul_b[0 +: MulBits] = zext_dot((Role == RoleDiffuse) ? att_q : factor_in);
      end
      // (Only the diffuse role takes SCALED; the guard keeps f_q, which only it writes, out of
      // the other roles' netlists.)
      StScaled: if (PastLights && Role == RoleDiffuse) begin  // diffuse: (N.L) f
        mul_a[0 +: MulBits] = zext_dot(dot_q);
        mul_b[0 +: MulBits] = zext_dot(f_q);
      end
      default: ;
    endcase
  end

  always_ff @(posedge clk_i) begin
    unique case (step_q)
      StPrep: begin
        if (SerialKi != 0)
          ki_q[ki_channel*(KiLow+1) +: KiLow+1] <= mul_p[0 +: KiLow+1];
        else if (!factor_path)
          for (int c = 0; c < 3; c++)
            ki_q[c*(KiLow+1) +: KiLow+1] <= mul_p[c*MulProdBits +: KiLow+1];
        xvec_q <= (Role == RoleAmbient) ? normal :
                  (Role == RoleSpecular && lkind_q == LKindDirectional) ? light_plus_eye :
                  (Role == RoleDiffuse || lhalf_q) ? to_light : eye_plus;
      end
      StNlut:
        if (factor_path)
          for (int c = 0; c < 2; c++)
            ki_q[c*(KiLow+1) +: KiLow+1] <= mul_p[c*MulProdBits +: KiLow+1];
      StNmul: begin
        // Processor 0's second normalization is E's; N stays.
        if (PastLights && Role == RoleAmbient && second_q) evec_q <= normalized;
        else                                 nvec_q <= normalized;
        // The second normalization's vector: eye - P (processor 0) or the half vector's sum.
        if (again) xvec_q <= (Role == RoleAmbient) ? eye_minus_p : half_sum;
      end
      // The paper's light model: the half vector's sum E + (P_p - P)/|P_p - P|.
      StHadd: if (!PastLights) xvec_q <= hadd_sum;
      StDot:  dot_q  <= dot_d;
      StPexp: pow_q  <= pow_d;
      StSdot: if (PastLights) begin
        cone_q  <= dot_d;
        below_q <= ({1'b0, dot_d} < {1'b0, lcut_q});
      end
      StSlog: if (PastLights) begin
        ki_q[2*(KiLow+1) +: KiLow+1] <= mul_p[2*MulProdBits +: KiLow+1];
        dist_q <= length;
      end
      StSmul: if (PastLights) kqd_q <= att_cut(mul_p[2*MulProdBits +: MulProdBits]);
      StSexp: if (PastLights) begin
        q_q   <= q_d;
        pow_q <= below_q ? {(DotBits+1){1'b0}} : pow_d;   // the cone: 0 outside
      end
      StArcp: if (PastLights) att_q <= att_d;
      StScale: if (PastLights) begin
        if (Role == RoleDiffuse) f_q <= f_d;
        else                     scaled_q <= scale_d;
      end
      StScaled: if (PastLights && Role == RoleDiffuse) scaled_q <= scale_d;
      default: ;
    endcase
  end

  // TERM: k I (N.A)^x, rounded half up onto the bus, added to I_in, saturated at 1.0. The bank
  // multiplies k I below 1.0; k I = 1.0 (k = I = 1.0, the one value of KiLow + 1 bits) gives
  // (N.A)^x shifted, and the ambient's x = 0 gives k I shifted.
  localparam integer ProdBits = KiLow + DotBits + 2;   // k I (N.A)^x <= 2^(KiLow + DotBits)
  localparam [ProdBits-1:0] TermHalf = {{(ProdBits-1){1'b0}}, 1'b1} << (TermShift - 1);
  localparam [IntW:0] IntOne = {2'b01, {IntensityBits{1'b0}}};
  logic [3*IntW-1:0] i_out;
  logic [ProdBits-1:0] product, term;
  logic [IntW:0]       sum;
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      if (Role == RoleAmbient)
        product = {{(ProdBits-KiLow-1){1'b0}}, ki_q[c*(KiLow+1) +: KiLow+1]} << DotBits;
      else if (ki_q[c*(KiLow+1) + KiLow])
        product = {{(ProdBits-DotBits-1){1'b0}}, dx} << KiLow;
      else
        product = mul_p[c*MulProdBits +: ProdBits];
      term    = (product + TermHalf) >> TermShift;   // <= 2^IntensityBits: fits IntW bits
      sum     = {1'b0, bus_q[BInt + c*IntW +: IntW]} + {1'b0, term[IntW-1:0]};
      i_out[c*IntW +: IntW] = (sum > IntOne) ? IntOne[IntW-1:0] : sum[IntW-1:0];
    end
  end
  wire unused_term = ^{term[ProdBits-1:IntW], mul_p};
  wire shades = (bus_q[BOp +: 3] == OpSurface) && loaded_q && lit && (step_q == StTerm);
  wire renormal = (Role == RoleAmbient) && (Normalize != 0) && (bus_q[BOp +: 3] == OpSurface);
  always_comb begin
    out_bus_o = bus_q;
    if (shades)   out_bus_o[BInt +: 3*IntW] = i_out;
    if (renormal) out_bus_o[BVecA +: 3*VecW] = nvec_q;
    // Past the paper: processor 0 hands E on; a diffuse processor its light's factor f (the
    // golden model's InFlight eye and factor).
    if (renormal) begin
      out_bus_o[BEye +: 3*VecW] = viewer_on ? evec_q : {(3*VecW){1'b0}};
      out_bus_o[BEyeOn]         = viewer_on;
    end
    if (Role == RoleDiffuse && bus_q[BOp +: 3] == OpSurface)
      out_bus_o[BFactor +: DotW] = (loaded_q && factor_path) ? f_q : {DotW{1'b0}};
  end
  wire unused_saturation = length_sat;   // counted by the golden model, not by the RTL

`ifndef SYNTHESIS
  // ---- Assertions (simulation; Verilator --assert).
  logic               held_q;   // a result was offered and not taken last cycle
  logic [BusBits-1:0] held_bus_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) held_q <= 1'b0;
    else         held_q <= out_valid_o && !out_ready_i;
  end
  always_ff @(posedge clk_i) held_bus_q <= out_bus_o;
  always_ff @(posedge clk_i) begin
    if (rst_ni) begin
      // The step register holds a step (no encoding outside step_e).
      StateValid: assert (step_q <= StHadd)
        else $error("processor %0d: step %0d", Index, step_q);
      // Valid is held until ready, with the same result (the valid/ready contract).
      ValidHeldUntilReady: assert (!held_q || (out_valid_o && out_bus_o == held_bus_q))
        else $error("processor %0d: result withdrawn or changed while not taken", Index);
      // Every step fits Table 4's cycles: TERM is reached by the last cycle.
      StepFitsCycles: assert (!(busy_q && count_q == cost_q) || waiting)
        else $error("processor %0d: step %0d at cycle %0d of %0d", Index, step_q, count_q, cost_q);
      // Every cost fits its counter and is at least one cycle (g_cost_check at elaboration).
      CostFitsCounter: assert (!accept || (in_cost != 0 && {1'b0, in_cost} == {1'b0, CostHandover} + {1'b0, work}))
        else $error("processor %0d: cost %0d", Index, in_cost);
      // Table 3: no positional light in the version without normalization.
      NoPositionalWithoutNormalization: assert (!(accept && in_mine && in_load && Normalize == 0)
                                                || in_lkind != LKindPositional);
      // Past the paper: no spot light, attenuation or local viewer without normalization, nor
      // with the paper's light model (LightModel = 0; the co-simulation refuses such a stream:
      // crates/rtl-cosim expect.rs check_light_model).
      NoFactorWithoutNormalization: assert (!(accept && in_mine && in_load && Normalize == 0)
                                            || !(in_bus_i[BSpot] || in_bus_i[BAtten] || in_bus_i[BViewer]));
      NoFactorWithoutLightModel: assert (!(accept && in_mine && in_load && LightModel == 0)
                                         || !(in_bus_i[BSpot] || in_bus_i[BAtten] || in_bus_i[BViewer]))
        else $error("processor %0d: a spot light, attenuation or local viewer with LightModel = 0", Index);
      // Slot 0 is the ambient light, the other slots are not.
      AmbientInSlotZero: assert (!(accept && in_mine && in_load)
                                 || ((Role == RoleAmbient) == (in_lkind == LKindAmbient)));
    end
  end
`endif
endmodule

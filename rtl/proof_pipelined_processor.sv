// proof_pipelined_processor: one shading processor of either version (sections 3.1-3.3,
// equation (5), I_out = I_in + k I (N.A)^x; crates/shading/src/processor.rs), fully pipelined:
// it takes a command in every cycle and puts each out exactly Latency cycles later, whatever
// the command (proof_timing::pipelined, docs/rtl.md "The fully pipelined processor"). Each
// product has a multiplier of its own and every stage a register; the valid bit travels with
// the data. Same arithmetic as proof_processor.sv (the co-simulation checks every output bit and
// cycle against the golden and the timing model). The stages of the longest role, the specular
// processor of the version including normalization:
//   IN     the command, registered; the light registers and the shadow counter read here
//   PREP   k.I (three multipliers); P_p - P or E + (P_p - P) (vector adders, saturating)
//   NORM   the vector normalized (proof_normalize_pipe, 9 stages)      positional light
//   HADD   E + normalized (P_p - P) (half vector, interpretation 8)      specular
//   NORM   the half vector normalized (9 stages)                        specular
//   DOT    N.A: three products, then summed, clamped, rounded (2 stages)  diffuse, specular
//   EXP    (N.A)^m (proof_exponent_pipe, 10 stages)                      specular
//   TERM   k I (N.A)^x (three multipliers), then rounded, + I_in, saturated (2 stages)
// A role or version without a unit has no stages for it: Latency is 4 (ambient) / 6 (diffuse) /
// 16 (specular) without normalization, 13 / 15 / 35 including it. Every command takes every
// stage; what it computes is used or not at the end (a load or shadow polygon leaves with its
// bus unchanged, a directional light's surface ignores the normalizations).
//
// Stall: none (accept-always). in_ready_o is 1 and the result leaves in its cycle: the next
// processor is of the same kind and the end of the pipeline (the filter stage) takes what it is
// given, as the timing model's last processor does. A global enable would put one net on every
// register of the pipeline into the cycle; OutputTaken checks that nobody needs it.
//
// Loads and shadow polygons in flight: the light registers and the shadow counter are read in
// IN, the cycle after a command is taken, and written when a load or shadow polygon is taken;
// with one command taken per cycle each command sees exactly the loads and shadow polygons
// before it. What the later stages need of the light (its kind, half, H or E, L) travels with
// the command from PREP on.
module proof_pipelined_processor #(
  parameter integer Index     = 0,
  parameter integer Normalize = 0,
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
  output logic               idle_o
);
  // ---- Role and slot of this processor (section 3.2), as proof_processor.sv.
  localparam [1:0] RoleAmbient = 2'd0, RoleDiffuse = 2'd1, RoleSpecular = 2'd2;
  localparam [1:0] Role = (Index == 0) ? RoleAmbient : ((Index % 2 == 1) ? RoleDiffuse : RoleSpecular);
  localparam integer SlotIndex = (Index + 1) / 2;
  localparam [SlotBits-1:0] Slot = SlotIndex[SlotBits-1:0];
  localparam integer TermShift = CoefBits + LightBits + DotBits - IntensityBits;
  localparam [DotBits:0] DotOne = {1'b1, {DotBits{1'b0}}};
  localparam integer KiLow = CoefBits + LightBits;   // k I <= 1.0 = 2^KiLow
  // Each multiplier signed MulBits x MulBits, MulBits as in proof_processor.sv (17 for the
  // paper profile: one MULT18X18D each on the ECP5).
  localparam integer MulKI   = ((CoefW > LightW) ? CoefW : LightW) + 1;
  localparam integer MulVec  = (VecW > TableFracBits + 2) ? VecW : TableFracBits + 2;
  localparam integer MulTerm = (KiLow + 1 > DotBits + 2) ? KiLow + 1 : DotBits + 2;
  localparam integer Mul1    = (MulKI > MulVec) ? MulKI : MulVec;
  localparam integer Mul2    = (MulTerm > ExpBits + 1) ? MulTerm : ExpBits + 1;
  localparam integer MulBits = (Mul1 > Mul2) ? Mul1 : Mul2;
  localparam integer MulProdBits = 2 * MulBits;

  // ---- The stage at whose register each unit's result is (IN is stage 1: a command taken at
  // the end of cycle t is in stage s's registers in cycle t + s). Latency is the output's.
  localparam integer HasNorm  = (Normalize != 0) ? 1 : 0;
  localparam integer HasHalf  = (Normalize != 0 && Role == RoleSpecular) ? 1 : 0;
  localparam integer HasDot   = (Role != RoleAmbient) ? 1 : 0;
  localparam integer HasExp   = (Role == RoleSpecular) ? 1 : 0;
  localparam integer NormStages = 9, DotStages = 2, ExpStages = 10;
  localparam integer SPrep  = 2;
  localparam integer SNorm1 = SPrep + HasNorm * NormStages;
  localparam integer SHadd  = SNorm1 + HasHalf;
  localparam integer SNorm2 = SHadd + HasHalf * NormStages;
  localparam integer SDot   = SNorm2 + HasDot * DotStages;
  localparam integer SExp   = SDot + HasExp * ExpStages;
  localparam integer Latency = SExp + 2;

  // ---- IN: the command, its valid bit, the stage valid bits (reset) travelling with it.
  logic [Latency:1]    valid_q;
  logic [BusBits-1:0]  bus_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) valid_q <= '0;
    else         valid_q <= {valid_q[Latency-1:1], in_valid_i};
  end
  always_ff @(posedge clk_i) bus_q <= in_bus_i;
  assign in_ready_o  = 1'b1;
  assign idle_o      = 1'b1;   // ready in every cycle (proof_pipeline.sv's ready network)
  assign out_valid_o = valid_q[Latency];

  // ---- The light registers (loading mode), written as a load of this slot is taken.
  logic [2:0]          in_op;
  logic                in_pixel, in_mine, in_load, accept;
  assign in_op    = in_bus_i[BOp +: 3];
  assign in_pixel = in_bus_i[BFlags];
  assign in_mine  = (in_bus_i[BSlot +: SlotBits] == Slot);
  assign in_load  = (in_op == OpDefine) || (in_op == OpRedefine);
  assign accept   = in_valid_i;
  logic                loaded_q, loaded_d;
  logic [1:0]          lkind_q;
  logic                lhalf_q;
  logic [3*LightW-1:0] lint_q;
  logic [3*VecW-1:0]   lvec_a_q, lvec_b_q;
  always_comb begin
    loaded_d = loaded_q;
    if (accept && in_mine && in_load)            loaded_d = 1'b1;
    if (accept && in_mine && in_op == OpDelete)  loaded_d = 1'b0;
  end
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) loaded_q <= 1'b0;
    else         loaded_q <= loaded_d;
  end
  always_ff @(posedge clk_i) begin
    if (accept && in_mine && in_load) begin
      lkind_q  <= in_bus_i[BLKind +: 2];
      lhalf_q  <= in_bus_i[BHalf];
      lint_q   <= in_bus_i[BLInt +: 3*LightW];
      lvec_a_q <= in_bus_i[BVecA +: 3*VecW];
      lvec_b_q <= in_bus_i[BVecB +: 3*VecW];
    end
  end

  // ---- The shadow counter (section 3.3): counts as a shadow polygon is taken, cleared by new
  // pixel; its lit_o in IN is the lit of the command there.
  logic lit;
  if (Role == RoleAmbient) begin : g_no_counter
    assign lit = 1'b1;
    logic unused_pixel;
    assign unused_pixel = in_pixel;
  end else begin : g_counter
    proof_shadow_counter #(.Bits(CounterBits)) u_counter (
      .clk_i, .rst_ni,
      .clear_i(accept && in_pixel),
      .count_i(accept && (in_op == OpShadow) && in_mine),
      .opens_i(in_bus_i[BOpens]),
      .lit_o(lit)
    );
  end

  // ---- PREP (from IN).
  localparam signed [VecW:0] VecMax = (1 <<< (VecW - 1)) - 1;
  localparam signed [VecW:0] VecMin = -(1 <<< (VecW - 1));
  function automatic [VecW-1:0] sat_vec(input signed [VecW:0] x);
    sat_vec = (x > VecMax) ? VecMax[VecW-1:0] : (x < VecMin) ? VecMin[VecW-1:0] : x[VecW-1:0];
  endfunction
  function automatic [MulBits-1:0] sext_vec(input [VecW-1:0] x);
    sext_vec = {{(MulBits-VecW){x[VecW-1]}}, x};
  endfunction
  logic [3*VecW-1:0]  normal_in, point_in, to_light, eye_plus;
  logic [3*CoefW-1:0] coef_in;
  assign normal_in = bus_q[BVecA +: 3*VecW];
  assign point_in  = bus_q[BVecB +: 3*VecW];
  assign coef_in   = bus_q[BCoef + 3 * CoefW * Role +: 3*CoefW];
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      to_light[c*VecW +: VecW] = sat_vec($signed(lvec_a_q[c*VecW +: VecW]) - $signed(point_in[c*VecW +: VecW]));
      eye_plus[c*VecW +: VecW] = sat_vec($signed(lvec_b_q[c*VecW +: VecW]) + $signed(to_light[c*VecW +: VecW]));
    end
  end
  logic [3*(KiLow+1)-1:0] ki_q;       // k I per channel, exact (<= 2^KiLow)
  logic [3*VecW-1:0]      xvec_q;     // the vector the first normalization takes
  logic [3*VecW-1:0]      ldir_q;     // the directional light's vector of this role (Table 2)
  logic [3*VecW-1:0]      leye_q;     // E (half vector)
  logic                   directional_q, half_q, shades_q, renormal_q;
  logic [3*MulProdBits-1:0] ki_p;
  always_comb begin
    for (int c = 0; c < 3; c++)
      ki_p[c*MulProdBits +: MulProdBits] = $signed({{(MulBits-CoefW){1'b0}}, coef_in[c*CoefW +: CoefW]})
                                           * $signed({{(MulBits-LightW){1'b0}}, lint_q[c*LightW +: LightW]});
  end
  always_ff @(posedge clk_i) begin
    for (int c = 0; c < 3; c++) ki_q[c*(KiLow+1) +: KiLow+1] <= ki_p[c*MulProdBits +: KiLow+1];
    xvec_q <= (Role == RoleAmbient) ? normal_in :
              (Role == RoleDiffuse || lhalf_q) ? to_light : eye_plus;
    ldir_q <= (Role == RoleDiffuse) ? lvec_a_q : lvec_b_q;
    leye_q <= lvec_b_q;
    directional_q <= (lkind_q == LKindDirectional) || (Normalize == 0);
    half_q        <= lhalf_q;
    shades_q      <= (bus_q[BOp +: 3] == OpSurface) && loaded_q && lit;
    renormal_q    <= (Role == RoleAmbient) && (Normalize != 0) && (bus_q[BOp +: 3] == OpSurface);
  end

  // ---- The bus beside the units: at DOT's input (N), EXP's (m) and TERM's second stage.
  logic [BusBits-1:0] bus_dot, bus_exp, bus_term;
  proof_delay #(.Width(BusBits), .Depth(SNorm2 - 1)) u_bus_dot (.clk_i, .in_i(bus_q), .out_o(bus_dot));
  proof_delay #(.Width(BusBits), .Depth(SDot - SNorm2)) u_bus_exp (.clk_i, .in_i(bus_dot), .out_o(bus_exp));
  proof_delay #(.Width(BusBits), .Depth(Latency - 1 - SDot)) u_bus_term (.clk_i, .in_i(bus_exp), .out_o(bus_term));
  // The flags of TERM, and k I at its first stage.
  logic shades_t, renormal_t;
  logic [3*(KiLow+1)-1:0] ki_t;
  proof_delay #(.Width(2), .Depth(Latency - 1 - SPrep)) u_flags (
    .clk_i, .in_i({shades_q, renormal_q}), .out_o({shades_t, renormal_t}));
  proof_delay #(.Width(3*(KiLow+1)), .Depth(SExp - SPrep)) u_ki (.clk_i, .in_i(ki_q), .out_o(ki_t));

  // ---- NORM (and HADD, NORM): the light vector of DOT; the ambient's normalized N.
  logic [3*VecW-1:0] nvec1, light_vec, nvec_term;
  logic [3*VecW-1:0] ldir_d, leye_h;
  logic              directional_d, half_d;
  if (HasNorm != 0) begin : g_norm
    proof_normalize_pipe #(.VecBits(VecW), .VecFracBits(VecFracBits), .IndexBits(RsqrtIndexBits),
                           .TableFracBits(TableFracBits), .Interpolation(Interpolation),
                           .MulBits(MulBits), .EvenFile(RsqrtEvenFile), .OddFile(RsqrtOddFile)) u_norm1 (
      .clk_i, .vec_i(xvec_q), .vec_o(nvec1)
    );
  end else begin : g_no_norm
    assign nvec1 = xvec_q;   // unused: no positional light without normalization (Table 3)
  end
  proof_delay #(.Width(3*VecW), .Depth(SNorm1 - SPrep)) u_leye (.clk_i, .in_i(leye_q), .out_o(leye_h));
  proof_delay #(.Width(3*VecW + 2), .Depth(SNorm2 - SPrep)) u_ldir (
    .clk_i, .in_i({ldir_q, directional_q, half_q}), .out_o({ldir_d, directional_d, half_d}));
  if (HasHalf != 0) begin : g_half
    // HADD: E + normalized (P_p - P), saturating; then its normalization. A positional light
    // with the printed H takes the first normalization (of E + (P_p - P)), waiting beside.
    logic [3*VecW-1:0] half_sum_q, nvec2, nvec1_d;
    always_ff @(posedge clk_i) begin
      for (int c = 0; c < 3; c++)
        half_sum_q[c*VecW +: VecW] <= sat_vec($signed(leye_h[c*VecW +: VecW]) + $signed(nvec1[c*VecW +: VecW]));
    end
    proof_normalize_pipe #(.VecBits(VecW), .VecFracBits(VecFracBits), .IndexBits(RsqrtIndexBits),
                           .TableFracBits(TableFracBits), .Interpolation(Interpolation),
                           .MulBits(MulBits), .EvenFile(RsqrtEvenFile), .OddFile(RsqrtOddFile)) u_norm2 (
      .clk_i, .vec_i(half_sum_q), .vec_o(nvec2)
    );
    proof_delay #(.Width(3*VecW), .Depth(SNorm2 - SNorm1)) u_nvec1 (.clk_i, .in_i(nvec1), .out_o(nvec1_d));
    assign light_vec = directional_d ? ldir_d : half_d ? nvec2 : nvec1_d;
  end else begin : g_no_half
    assign light_vec = directional_d ? ldir_d : nvec1;
    logic unused_half;
    assign unused_half = ^{half_d, leye_h};
  end
  // The ambient's N := N / |N| waits for TERM's second stage.
  proof_delay #(.Width(3*VecW), .Depth(Latency - 1 - SNorm1)) u_nvec_term (
    .clk_i, .in_i(nvec1), .out_o(nvec_term));

  // ---- DOT: N.A clamped and rounded (proof_dot), the products registered before the sum.
  logic [DotBits:0] dot_e;   // N.A at EXP's input
  if (HasDot != 0) begin : g_dot
    logic [3*MulProdBits-1:0] dot_p_q;
    logic [DotBits:0]         dot_d, dot_q;
    always_ff @(posedge clk_i) begin
      for (int c = 0; c < 3; c++)
        dot_p_q[c*MulProdBits +: MulProdBits] <= $signed(sext_vec(bus_dot[BVecA + c*VecW +: VecW]))
                                                 * $signed(sext_vec(light_vec[c*VecW +: VecW]));
    end
    proof_dot #(.VecBits(VecW), .VecFracBits(VecFracBits), .DotBits(DotBits),
                .ProdBits(MulProdBits)) u_dot (.product_i(dot_p_q), .dot_o(dot_d));
    always_ff @(posedge clk_i) dot_q <= dot_d;
    assign dot_e = dot_q;
  end else begin : g_no_dot
    assign dot_e = DotOne;
    logic unused_dot;
    assign unused_dot = ^light_vec;
  end

  // ---- EXP: (N.A)^m.
  logic [DotBits:0] dx;      // TERM's factor (N.A)^x: 1 (ambient), N.A (diffuse), (N.A)^m
  if (HasExp != 0) begin : g_exp
    proof_exponent_pipe #(.DotBits(DotBits), .ExpBits(ExpBits), .LogIndexBits(LogIndexBits),
                          .ExpIndexBits(ExpIndexBits), .TableFracBits(TableFracBits),
                          .Interpolation(Interpolation), .MulBits(MulBits), .LogFile(LogFile),
                          .ExpFile(ExpFile)) u_exponent (
      .clk_i, .dot_i(dot_e), .m_i(bus_exp[BM +: ExpBits]), .pow_o(dx)
    );
  end else begin : g_no_exp
    assign dx = dot_e;
  end

  // ---- TERM: k I (N.A)^x, then rounded half up onto the bus, + I_in, saturated at 1.0 (as
  // proof_processor.sv: k I = 1.0 gives (N.A)^x shifted, the ambient's x = 0 k I shifted).
  localparam integer ProdBits = KiLow + DotBits + 2;
  localparam [ProdBits-1:0] TermHalf = {{(ProdBits-1){1'b0}}, 1'b1} << (TermShift - 1);
  localparam [IntW:0] IntOne = {2'b01, {IntensityBits{1'b0}}};
  logic [3*ProdBits-1:0] product_d, product_q;
  logic [3*MulProdBits-1:0] term_p;
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      term_p[c*MulProdBits +: MulProdBits] = $signed({{(MulBits-KiLow){1'b0}}, ki_t[c*(KiLow+1) +: KiLow]})
                                             * $signed({{(MulBits-DotBits-1){1'b0}}, dx});
      if (Role == RoleAmbient)
        product_d[c*ProdBits +: ProdBits] = {{(ProdBits-KiLow-1){1'b0}}, ki_t[c*(KiLow+1) +: KiLow+1]} << DotBits;
      else if (ki_t[c*(KiLow+1) + KiLow])
        product_d[c*ProdBits +: ProdBits] = {{(ProdBits-DotBits-1){1'b0}}, dx} << KiLow;
      else
        product_d[c*ProdBits +: ProdBits] = term_p[c*MulProdBits +: ProdBits];
    end
  end
  always_ff @(posedge clk_i) product_q <= product_d;
  logic [3*IntW-1:0]     i_out;
  logic [3*ProdBits-1:0] term;
  logic [3*(IntW+1)-1:0] sum;
  always_comb begin
    for (int c = 0; c < 3; c++) begin
      term[c*ProdBits +: ProdBits] = (product_q[c*ProdBits +: ProdBits] + TermHalf) >> TermShift;  // <= 2^IntensityBits
      sum[c*(IntW+1) +: IntW+1] = {1'b0, bus_term[BInt + c*IntW +: IntW]} + {1'b0, term[c*ProdBits +: IntW]};
      i_out[c*IntW +: IntW] = (sum[c*(IntW+1) +: IntW+1] > IntOne) ? IntOne[IntW-1:0] : sum[c*(IntW+1) +: IntW];
    end
  end
  logic unused_products;
  always_comb begin
    unused_products = 1'b0;
    for (int c = 0; c < 3; c++)
      unused_products = unused_products ^ (^ki_p[c*MulProdBits+KiLow+1 +: MulProdBits-KiLow-1])
                        ^ (^term_p[c*MulProdBits+ProdBits +: MulProdBits-ProdBits])
                        ^ (^term[c*ProdBits+IntW +: ProdBits-IntW]);
  end
  always_ff @(posedge clk_i) begin
    // The words handed on past the paper (BEye, BEyeOn, BFactor) pass unchanged: this design
    // has the paper's light model only (the co-simulation refuses a stream past it).
    out_bus_o <= {bus_term[BusBits-1:BInt+3*IntW],
                  shades_t ? i_out : bus_term[BInt +: 3*IntW],
                  bus_term[BVecB +: CmdBits - BVecB],
                  renormal_t ? nvec_term : bus_term[BVecA +: 3*VecW],
                  bus_term[BVecA-1:0]};
  end

`ifndef SYNTHESIS
  // ---- Assertions (simulation; Verilator --assert).
  always_ff @(posedge clk_i) begin
    if (rst_ni) begin
      // Accept-always: the next processor or the end of the stage takes every result.
      OutputTaken: assert (!out_valid_o || out_ready_i)
        else $error("pipelined processor %0d: a result not taken (no stall in this design)", Index);
      // Table 3: no positional light in the version without normalization.
      NoPositionalWithoutNormalization: assert (!(accept && in_mine && in_load && Normalize == 0)
                                                || in_bus_i[BLKind +: 2] != LKindPositional);
      // Slot 0 is the ambient light, the other slots are not.
      AmbientInSlotZero: assert (!(accept && in_mine && in_load)
                                 || ((Role == RoleAmbient) == (in_bus_i[BLKind +: 2] == LKindAmbient)));
    end
  end
  // The stages add up to the latency the timing model has (proof_timing::pipelined).
  initial LatencyOfTheRole: assert (Latency == ((Normalize != 0) ?
      ((Role == RoleAmbient) ? 13 : (Role == RoleDiffuse) ? 15 : 35) :
      ((Role == RoleAmbient) ? 4 : (Role == RoleDiffuse) ? 6 : 16)));
`endif
endmodule

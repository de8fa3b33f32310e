// The co-simulation test bench (docs/rtl.md): feeds recorded command words (NAME.cmd, from
// crates/rtl-cosim) into proof_tb_top as fast as the pipeline takes them and checks every
// processor's output of every surface -- its three intensities and the cycle it leaves the
// processor -- against NAME.exp (golden model + timing model). It stops at the first mismatch
// and prints cycle, pixel, processor, field, expected and actual.
//
//   proof_tb --cmd NAME.cmd --exp NAME.exp --sel 0|1|2 [--out NAME.out]   (2: the linked pipeline)
//
// A line "D CYCLE" of NAME.cmd holds the next command back until CYCLE (the pipeline has
// drained: a frame starting on an empty pipeline, as crates/timing frame.rs times it). With
// --out, every surface leaving the pipeline is written as "cycle tag r g b" (hex), the RTL's
// own outputs for the filter stage (`proof render --rtl`).
#include "Vproof_tb_top.h"
#include "verilated.h"
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

namespace {

struct Surface {
  long command;
  long frame, x, y;
  uint64_t tag;
};

struct Event {
  size_t surface;
  uint64_t cycle;
  uint64_t rgb[3];
};

// Bits [lo, lo + n) of a Verilator port, narrow or wide.
uint64_t Bits(uint64_t v, int lo, int n) { return (v >> lo) & (n >= 64 ? ~0ull : ((1ull << n) - 1)); }
template <std::size_t W>
uint64_t Bits(const VlWide<W>& w, int lo, int n) {
  uint64_t r = 0;
  for (int b = 0; b < n; ++b) {
    int i = lo + b;
    if ((w[i / 32] >> (i % 32)) & 1u) r |= 1ull << b;
  }
  return r;
}

// A hex string, most significant digit first, into a wide port.
template <std::size_t W>
void SetHex(VlWide<W>& w, const std::string& hex) {
  for (std::size_t i = 0; i < W; ++i) w[i] = 0;
  int bit = 0;
  for (int i = static_cast<int>(hex.size()) - 1; i >= 0; --i, bit += 4) {
    char c = hex[i];
    uint32_t nib = (c <= '9') ? c - '0' : (c | 0x20) - 'a' + 10;
    if (bit / 32 < static_cast<int>(W)) w[bit / 32] |= nib << (bit % 32);
  }
}

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "proof_tb: %s\n", what);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  Verilated::commandArgs(argc, argv);
  const char* cmd_path = nullptr;
  const char* exp_path = nullptr;
  const char* out_path = nullptr;
  int sel = -1;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--cmd")) cmd_path = argv[++i];
    else if (!std::strcmp(argv[i], "--exp")) exp_path = argv[++i];
    else if (!std::strcmp(argv[i], "--sel")) sel = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--out")) out_path = argv[++i];
  }
  if (!cmd_path || !exp_path || sel < 0 || sel > 2) Fail("usage: proof_tb --cmd F --exp F --sel 0|1|2");

  // ---- Read the command words and the expectations.
  std::vector<std::string> words;
  std::vector<uint64_t> hold;  // the cycle before which each word is not offered
  uint64_t hold_next = 0;
  char line[1024];
  FILE* f = std::fopen(cmd_path, "r");
  if (!f) Fail("cannot open the command file");
  while (std::fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    if (line[0] == 'D') {
      unsigned long long t;
      if (std::sscanf(line, "D %llu", &t) != 1) Fail("bad D line");
      hold_next = t;
      continue;
    }
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    if (!s.empty()) {
      words.push_back(s);
      hold.push_back(hold_next);
      hold_next = 0;
    }
  }
  std::fclose(f);

  std::vector<Surface> surfaces;
  std::vector<std::deque<Event>> events;
  int processors = 0;
  f = std::fopen(exp_path, "r");
  if (!f) Fail("cannot open the expectation file");
  while (std::fgets(line, sizeof line, f)) {
    if (line[0] == '#') {
      char prof[64], ver[64];
      int pairs = 0;
      if (std::sscanf(line, "# proof-rtl-cosim expected 1 %63s %63s %d %d", prof, ver, &pairs, &processors) != 4)
        Fail("bad expectation header");
      events.resize(processors);
    } else if (line[0] == 'S') {
      Surface s{};
      unsigned long long tag;
      size_t idx;
      if (std::sscanf(line, "S %zu %ld %ld %ld %ld %llx", &idx, &s.command, &s.frame, &s.x, &s.y, &tag) != 6)
        Fail("bad S line");
      s.tag = tag;
      surfaces.push_back(s);
    } else if (line[0] == 'P') {
      int p;
      unsigned long long cyc, r, g, b;
      if (std::sscanf(line, "P %d %llu %llx %llx %llx", &p, &cyc, &r, &g, &b) != 5 || p >= processors)
        Fail("bad P line");
      events[p].push_back(Event{surfaces.size() - 1, cyc, {r, g, b}});
    }
  }
  std::fclose(f);

  // ---- Reset, then one command offered per cycle while the pipeline takes them.
  FILE* out = nullptr;
  if (out_path && !(out = std::fopen(out_path, "w"))) Fail("cannot open the output file");
  auto* top = new Vproof_tb_top;
  top->sel_i = sel;
  top->clk_i = 0;
  top->rst_ni = 0;
  top->cmd_valid_i = 0;
  for (int i = 0; i < 4; ++i) {
    top->clk_i = !top->clk_i;
    top->eval();
  }
  top->rst_ni = 1;
  top->eval();

  // Bits of one intensity channel: the profile's intensity_bits + 1 (given by the build).
  const int ch = PROOF_INTENSITY_W;
  size_t next = 0, outputs = 0, left = 0;
  for (auto& q : events) left += q.size();
  const uint64_t last_expected = left ? events[processors - 1].back().cycle : 0;
  uint64_t cycle = 0;
  auto mismatch = [&](int p, const Event* e, const char* field, uint64_t expected, uint64_t actual, bool have) {
    const Surface* s = e ? &surfaces[e->surface] : nullptr;
    std::printf("MISMATCH cycle=%llu", static_cast<unsigned long long>(cycle));
    if (s)
      std::printf(" pixel=(%ld,%ld) frame=%ld surface=%zu command=%ld", s->x, s->y, s->frame, e->surface, s->command);
    std::printf(" processor=%d field=%s expected=0x%llx", p, field, static_cast<unsigned long long>(expected));
    if (have) std::printf(" actual=0x%llx\n", static_cast<unsigned long long>(actual));
    else std::printf(" actual=none\n");
    std::exit(1);
  };
  while (left > 0) {
    // Offer the next command.
    top->clk_i = 0;
    top->cmd_valid_i = next < words.size() && cycle >= hold[next];
    if (next < words.size()) SetHex(top->cmd_i, words[next]);
    top->eval();
    // Sample the transfers of this cycle's rising edge.
    for (int p = 0; p < processors; ++p) {
      bool fire = Bits(top->tap_valid_o, p, 1);
      std::deque<Event>& q = events[p];
      if (fire) {
        if (q.empty()) mismatch(p, nullptr, "surface", 0, 1, true);
        const Event& e = q.front();
        if (e.cycle != cycle) mismatch(p, &e, "cycle", e.cycle, cycle, true);
        static const char* names[3] = {"I_out[r]", "I_out[g]", "I_out[b]"};
        for (int c = 0; c < 3; ++c) {
          uint64_t got = Bits(top->tap_intensity_o, (p * 3 + c) * ch, ch);
          if (got != e.rgb[c]) mismatch(p, &e, names[c], e.rgb[c], got, true);
        }
        if (p == processors - 1) {
          const Surface& s = surfaces[e.surface];
          if (!top->out_valid_o) mismatch(p, &e, "out_valid", 1, 0, true);
          if (top->out_tag_o != s.tag) mismatch(p, &e, "tag", s.tag, top->out_tag_o, true);
          for (int c = 0; c < 3; ++c) {
            uint64_t got = Bits(top->out_intensity_o, c * ch, ch);
            if (got != e.rgb[c]) mismatch(p, &e, "out_intensity", e.rgb[c], got, true);
          }
          ++outputs;
          if (out)
            std::fprintf(out, "%llu %llx %llx %llx %llx\n", static_cast<unsigned long long>(cycle),
                         static_cast<unsigned long long>(top->out_tag_o),
                         static_cast<unsigned long long>(Bits(top->out_intensity_o, 0, ch)),
                         static_cast<unsigned long long>(Bits(top->out_intensity_o, ch, ch)),
                         static_cast<unsigned long long>(Bits(top->out_intensity_o, 2 * ch, ch)));
        }
        q.pop_front();
        --left;
      } else if (!q.empty() && q.front().cycle <= cycle) {
        mismatch(p, &q.front(), "cycle", q.front().cycle, 0, false);
      }
    }
    if (top->cmd_valid_i && top->cmd_ready_o) ++next;
    top->clk_i = 1;
    top->eval();
    ++cycle;
    if (cycle > last_expected + 1000) Fail("no progress: the pipeline hangs");
  }
  std::printf("PASS surfaces=%zu processor_outputs=%zu commands=%zu cycles=%llu\n", outputs,
              outputs * static_cast<size_t>(processors), next, static_cast<unsigned long long>(cycle));
  if (out) std::fclose(out);
  top->final();
  delete top;
  return 0;
}

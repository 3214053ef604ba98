#pragma once
/// Two-level factorial designs: full 2^k and regular fractions 2^(k-p) given by generators,
/// with their defining relation, alias structure and resolution (Montgomery, Design and
/// Analysis of Experiments, ch. 6 and 8; Box, Hunter & Hunter, ch. 6).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ft4dem::doe {

/// A product of factors (an effect or a word of the defining relation) as a bit set:
/// bit i set = factor i is in the product. 0 is the identity I.
using Word = std::uint32_t;

/// At most this many factors (letters A..Z without I).
inline constexpr int MAX_FACTORS = 25;
/// At most this many factorial runs in one design.
inline constexpr int MAX_RUNS = 1 << 16;

/// Letter of factor i in the usual notation: A, B, ..., H, J, K, ... (I is the identity).
char factor_letter(int i);
/// "ABD" for a word; "I" for the identity.
std::string word_letters(Word w);
/// Number of factors in a word.
int word_length(Word w);

/// Generated factor = sign * product of the factors in `word` (e.g. E = ABCD).
struct Generator {
  int factor = 0;
  Word word = 0;
  int sign = 1;
};

/// A word of the defining relation with its sign (I = +ABCDE).
struct SignedWord {
  Word word = 0;
  int sign = 1;
};

/// An effect and the effects it is aliased with (A = BCDE).
struct AliasChain {
  Word effect = 0;
  std::vector<SignedWord> aliases;
};

/// Parses "E = ABCD", "E = -ABCD" or, with factor names, "k = mu_s*mu_r*e_p*Y".
/// Letters or names refer to `names` (in factor order). Throws InputError naming the
/// unknown factor or the mistake.
Generator parse_generator(const std::string& text, const std::vector<std::string>& names);
/// "E = ABCD" (letters).
std::string generator_text(const Generator& g);

/// A regular two-level design 2^(k-p). The base factors (those no generator defines) run
/// through standard (Yates) order, first base factor fastest; generated factors follow.
class FactorialDesign {
 public:
  FactorialDesign() = default;
  /// 2^k, all runs.
  static FactorialDesign full(int k);
  /// 2^(k-p) with p = generators.size(); throws InputError when the generators are not a
  /// valid fraction (unknown factor, a factor generated twice, a generator using a generated
  /// factor, a main effect aliased with another, more factors than runs).
  static FactorialDesign fractional(int k, std::vector<Generator> generators);
  /// The standard minimum-aberration 2^(k-p): from the textbook table where it lists (k, p),
  /// otherwise found by exhaustive search over the generator words.
  static FactorialDesign minimum_aberration(int k, int p);
  /// The tabulated generators for (k, p), empty when the table has no entry.
  static std::vector<Generator> tabulated_generators(int k, int p);
  /// Minimum-aberration generators found by search (throws InputError when too large).
  static std::vector<Generator> searched_generators(int k, int p);

  int factors() const { return k_; }
  int fraction() const { return static_cast<int>(generators_.size()); }
  int runs() const { return 1 << (k_ - fraction()); }
  const std::vector<Generator>& generators() const { return generators_; }

  /// The 2^p - 1 words of the defining relation besides I, shortest first.
  std::vector<SignedWord> defining_relation() const;
  /// Length of the shortest word of the defining relation; nullopt for a full design.
  std::optional<int> resolution() const;
  /// A_3, A_4, ..., A_k: how many words of each length the defining relation has
  /// (index 0 is length 3).
  std::vector<int> word_length_pattern() const;
  /// Alias chains of every main effect and every interaction up to `max_order` factors,
  /// each chain listed once (at its lowest-order, first-in-order effect).
  std::vector<AliasChain> aliases(int max_order = 2) const;

  /// Coded levels (-1/+1), runs x factors, in standard order of the base factors.
  std::vector<std::vector<int>> coded() const;
  /// Whether a run of the full 2^k (coded -1/+1) belongs to this fraction.
  bool contains(const std::vector<int>& run) const;

  /// "2^5" or "2^(5-1)".
  std::string name() const;
  /// The defining relation "I = ABCDE" or "I = ABD = ACE = BCDE"; "" for a full design.
  std::string defining_relation_text() const;
  /// A multi-line, human-readable summary: runs, generators, defining relation, resolution,
  /// word-length pattern and alias chains (main effects and two-factor interactions).
  /// `names` label the letters (may be empty).
  std::string describe(const std::vector<std::string>& names) const;

 private:
  int k_ = 0;
  std::vector<Generator> generators_;
};

/// Roman numeral for a resolution (III, IV, V, ...).
std::string roman(int n);

}  // namespace ft4dem::doe

// The instruction encoder's vocabulary: the words of every task's instruction templates and
// variation words, lower-cased, punctuation split off; unknown words map to one token. Index 0 is
// padding, 1 the unknown word.
#pragma once

#include <string>
#include <vector>

namespace tudp::policy {

class Vocabulary {
 public:
  Vocabulary() = default;
  // from sentences (the instructions of every task and variation)
  explicit Vocabulary(const std::vector<std::string>& sentences);
  static constexpr int kPad = 0;
  static constexpr int kUnknown = 1;

  int size() const { return static_cast<int>(words_.size()) + 2; }
  const std::vector<std::string>& words() const { return words_; }
  // word ids of a sentence, at most max_words, padded with kPad to max_words
  std::vector<int> encode(const std::string& sentence, int max_words) const;
  static std::vector<std::string> tokenize(const std::string& sentence);

  static Vocabulary from_words(std::vector<std::string> words);

 private:
  std::vector<std::string> words_;  // sorted
};

}  // namespace tudp::policy

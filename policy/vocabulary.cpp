#include "policy/vocabulary.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace tudp::policy {

std::vector<std::string> Vocabulary::tokenize(const std::string& sentence) {
  std::vector<std::string> out;
  std::string word;
  auto flush = [&] {
    if (!word.empty()) out.push_back(word);
    word.clear();
  };
  for (char c : sentence) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) {
      word += static_cast<char>(std::tolower(u));
    } else {
      flush();
      if (!std::isspace(u)) out.emplace_back(1, c);
    }
  }
  flush();
  return out;
}

Vocabulary::Vocabulary(const std::vector<std::string>& sentences) {
  std::set<std::string> all;
  for (const auto& s : sentences) {
    for (auto& w : tokenize(s)) all.insert(w);
  }
  words_.assign(all.begin(), all.end());
}

Vocabulary Vocabulary::from_words(std::vector<std::string> words) {
  Vocabulary v;
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());
  v.words_ = std::move(words);
  return v;
}

std::vector<int> Vocabulary::encode(const std::string& sentence, int max_words) const {
  std::vector<int> ids;
  for (const auto& w : tokenize(sentence)) {
    if (static_cast<int>(ids.size()) >= max_words) break;
    const auto it = std::lower_bound(words_.begin(), words_.end(), w);
    ids.push_back(it != words_.end() && *it == w ? static_cast<int>(it - words_.begin()) + 2 : kUnknown);
  }
  ids.resize(static_cast<size_t>(max_words), kPad);
  return ids;
}

}  // namespace tudp::policy

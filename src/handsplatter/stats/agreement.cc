#include "handsplatter/stats/agreement.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs::stats {

namespace {

int rank_in(const std::vector<std::string>& order, const std::string& name) {
  const auto it = std::find(order.begin(), order.end(), name);
  return it == order.end() ? static_cast<int>(order.size()) : static_cast<int>(it - order.begin());
}

struct LabelOrder {
  bool operator()(const std::pair<std::string, std::string>& a,
                  const std::pair<std::string, std::string>& b) const {
    const auto ka = std::tuple(finger_rank(a.first), a.first, joint_rank(a.second), a.second);
    const auto kb = std::tuple(finger_rank(b.first), b.first, joint_rank(b.second), b.second);
    return ka < kb;
  }
};

}  // namespace

int finger_rank(const std::string& finger) {
  static const std::vector<std::string> order = {"thumb", "index", "middle", "ring", "small"};
  return rank_in(order, finger);
}

int joint_rank(const std::string& joint) {
  static const std::vector<std::string> order = {"CMC", "MCP", "PIP", "DIP", "IP"};
  return rank_in(order, joint);
}

std::string grouping_name(Grouping g) {
  switch (g) {
    case Grouping::kAll:
      return "all";
    case Grouping::kFinger:
      return "finger";
    case Grouping::kJoint:
      return "joint";
    case Grouping::kFingerJoint:
      return "finger-joint";
  }
  return "?";
}

std::vector<Grouping> parse_groupings(const std::string& list) {
  std::vector<Grouping> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    Grouping g;
    if (item == "finger") {
      g = Grouping::kFinger;
    } else if (item == "joint") {
      g = Grouping::kJoint;
    } else if (item == "finger-joint") {
      g = Grouping::kFingerJoint;
    } else {
      throw OptionError("unknown grouping '" + item + "' (use finger, joint, finger-joint)", &list, "grouping");
    }
    if (std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
  }
  return out;
}

void AgreementOptions::check() const {
  loa.check();
  for (Grouping g : groupings) {
    if (g == Grouping::kAll) throw OptionError("'all' is always reported", &groupings, "AgreementOptions::groupings");
  }
}

GroupResult analyse_group(Grouping grouping, std::string label, std::vector<MatchedPair> pairs,
                          const LoaOptions& options, RepeatedEstimator estimator) {
  GroupResult g;
  g.grouping = grouping;
  g.label = std::move(label);
  g.pairs = std::move(pairs);
  std::vector<double> differences;
  std::vector<double> means;
  std::vector<double> ratings;  // [n, 2]: reference, measured
  std::map<std::pair<std::string, std::string>, std::vector<double>> by_hand;
  for (const MatchedPair& p : g.pairs) {
    differences.push_back(p.difference());
    means.push_back(p.mean());
    ratings.insert(ratings.end(), {p.reference, p.measured});
    by_hand[{p.key.subject, p.key.hand}].push_back(p.difference());
  }
  std::vector<std::vector<double>> clusters;
  for (auto& [hand, d] : by_hand) clusters.push_back(std::move(d));
  g.loa = limits_of_agreement(differences, options);
  g.repeated = repeated_limits_of_agreement(clusters, options, estimator);
  g.proportional = proportional_bias(means, differences, options.confidence);
  g.accuracy = accuracy(differences);
  g.icc = intraclass_correlation(ratings, 2, options.confidence);
  return g;
}

AgreementReport analyse_agreement(Matching matching, const AgreementOptions& options) {
  options.check();
  AgreementReport report;
  report.options = options;
  report.groups.push_back(analyse_group(Grouping::kAll, "all", matching.pairs, options.loa, options.repeated));
  for (Grouping grouping : options.groupings) {
    std::map<std::pair<std::string, std::string>, std::vector<MatchedPair>, LabelOrder> split;
    for (const MatchedPair& p : matching.pairs) {
      const std::string finger = grouping == Grouping::kJoint ? "" : p.key.finger;
      const std::string joint = grouping == Grouping::kFinger ? "" : p.key.joint;
      split[{finger, joint}].push_back(p);
    }
    for (auto& [key, pairs] : split) {
      const std::string label = key.first.empty()    ? key.second
                                : key.second.empty() ? key.first
                                                     : key.first + " " + key.second;
      report.groups.push_back(analyse_group(grouping, label, std::move(pairs), options.loa, options.repeated));
    }
  }
  report.matching = std::move(matching);
  return report;
}

}  // namespace hs::stats

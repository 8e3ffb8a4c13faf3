#include "physics_mapper/core/search/proposal_parameters.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using P = ProposalParameters;

ParameterField<ProposalParameters> hypothesesField()
{
  ParameterField<P> field(
      "propose_hypotheses", ParameterType::kStringList,
      [](const P& p)
      {
        Value names = Value::list();
        if (p.mean)
          names.append(Value::string("mean"));
        if (p.settled)
          names.append(Value::string("settled"));
        return names;
      },
      [](const ParameterSpec& spec, const Value& value, P* p)
      { parseProposals(stringListValue(spec, value), p, nullptr); });
  return field.choices({"mean", "settled"})
      .describe(
          "Hypotheses the search adds itself: each object's weighted mean pose, the rest poses of unstable "
          "configurations");
}

ParameterList<ProposalParameters> makeFields()
{
  ParameterList<P> f;
  f.add(hypothesesField());
  f.add(numberParameter("propose_mean_share", &P::mean_share)
            .range(ParameterRange::aboveUpTo(0.0, 1e6))
            .describe("A mean proposal's probability, as a share of the object's most probable hypothesis'"));
  f.add(numberParameter("propose_settled_share", &P::settled_share)
            .range(ParameterRange::aboveUpTo(0.0, 1e6))
            .describe("A settled proposal's probability, as a share of the hypothesis it settled from"));
  f.add(integerParameter("propose_max_settled", &P::max_settled_configurations)
            .range(ParameterRange::closed(0.0, 1000.0))
            .describe("Most unstable configurations settled for proposals"));
  return f;
}
}  // namespace

std::string ProposalParameters::validate() const
{
  return fields().validate(*this);
}

const ParameterList<ProposalParameters>& ProposalParameters::fields()
{
  static const ParameterList<ProposalParameters> list = makeFields();
  return list;
}

bool parseProposals(const std::vector<std::string>& names, ProposalParameters* out, std::string* bad)
{
  ProposalParameters p = *out;
  p.mean = false;
  p.settled = false;
  for (const std::string& name : names)
  {
    if (name == "mean")
      p.mean = true;
    else if (name == "settled")
      p.settled = true;
    else
    {
      if (bad)
        *bad = name;
      return false;
    }
  }
  *out = p;
  return true;
}

}  // namespace core
}  // namespace physics_mapper

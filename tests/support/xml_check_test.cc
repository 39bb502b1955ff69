// The XML well-formedness check on documents that are and are not.
#include "tests/support/xml_check.h"

#include <gtest/gtest.h>

namespace mg::testing {
namespace {

TEST(XmlCheck, AcceptsWellFormedDocuments) {
  for (const char* good : {
           "<?xml version=\"1.0\"?>\n<svg a=\"1\"><g><path d='M0 0'/></g>&amp;<!-- c --></svg>\n",
           "<a x=\"1\"><b/>t &amp; u</a>",
           "<!-- before --><a>&#60;&#x3C;&lt;&gt;&quot;&apos;</a>\n<!-- after -->",
           "<a><![CDATA[ 1 < 2 & more ]]><?pi data?></a>",
           "<svg:a xmlns:svg=\"u\" y = 'v'\n z=\"&amp;\"></svg:a>",
       }) {
    EXPECT_EQ(xml_wellformedness_error(good), "") << good;
  }
}

TEST(XmlCheck, RejectsMalformedDocumentsNamingTheOffset) {
  for (const char* bad : {"<svg><g></svg>", "<svg a=1></svg>", "<svg>&nope;</svg>", "<svg></svg><svg></svg>",
                          "<svg><g>", "", "   ", "<a><b></a></b>", "<a x=1/>", "<a>&nope;</a>", "<a x=\"<\"/>",
                          "<a/><b/>", "<a>", "<a x=\"1\" x=\"2\"/>", "<a>1 < 2</a>", "text", "<a x=\"1\"y=\"2\"/>",
                          "<!DOCTYPE a><a/>", "<a/><?xml version=\"1.0\"?>", "<![CDATA[x]]><a/>", "<a>&#;</a>",
                          "<a>&#x;</a>", "<1a/>", "<a><!-- open </a>", "<?xml version=\"1.0\"", "<a></ a>"}) {
    const std::string error = xml_wellformedness_error(bad);
    EXPECT_NE(error, "") << bad;
    EXPECT_NE(error.find(" at byte "), std::string::npos) << bad << ": " << error;
  }
  EXPECT_EQ(xml_wellformedness_error("<a><b></a>"), "</a> closes <b> at byte 6");
}

}  // namespace
}  // namespace mg::testing

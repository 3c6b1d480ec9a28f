"""The sources silocheck cites, and how to find them in a reference string.

Results cite a published source as ``Author (year)`` (with the equation or section) and what
the project derived or corrected as a page of its theory docs,
``docs/theory/<page>.md#<anchor>``. :data:`SOURCES` holds the full bibliographic entry of
every published source, so that a report can print the list, and :func:`citations` and
:func:`docs_links` find both kinds of pointer in a string. ``docs/theory/README.md`` lists the
same entries (a test keeps the two equal, and checks that every reference a result gives
resolves).
"""

from __future__ import annotations

import re

#: Citation key -> full entry. Keys are how code and results cite the source.
SOURCES: dict[str, str] = {
    "ACI 313": "ACI Committee 313. Standard Practice for Design and Construction of Concrete Silos and Stacking Tubes for Storing Granular Materials (ACI 313) and Commentary (ACI 313R). American Concrete Institute, Farmington Hills, MI.",
    "Airy (1897)": "Airy, W. (1897). The pressure of grain. Minutes of Proceedings of the Institution of Civil Engineers 131, 347-358.",
    "Beverloo et al. (1961)": "Beverloo, W. A., Leniger, H. A. and van de Velde, J. (1961). The flow of granular solids through orifices. Chemical Engineering Science 15, 260-269.",
    "Brent (1973)": "Brent, R. P. (1973). Algorithms for Minimization without Derivatives. Prentice-Hall, Englewood Cliffs, NJ.",
    "EN 1991-4:2006": "CEN (2006). EN 1991-4:2006 Eurocode 1: Actions on structures. Part 4: Silos and tanks. European Committee for Standardization, Brussels.",
    "Caquot & Kerisel (1948)": "Caquot, A. and Kerisel, J. (1948). Tables for the Calculation of Passive Pressure, Active Pressure and Bearing Capacity of Foundations. Gauthier-Villars, Paris.",
    "Carson & Craig (2015)": "Carson, J. W. and Craig, D. A. (2015). Silo design codes: their limits and inconsistencies. Procedia Engineering 102, 647-656.",
    "Coulomb (1776)": "Coulomb, C. A. (1776). Essai sur une application des règles de maximis et minimis à quelques problèmes de statique, relatifs à l'architecture. Mémoires de Mathématique et de Physique, présentés à l'Académie Royale des Sciences par divers Savans 7, 343-382.",
    "Davidson & Nedderman (1973)": "Davidson, J. F. and Nedderman, R. M. (1973). The hour-glass theory of hopper flow. Transactions of the Institution of Chemical Engineers 51, 29-35.",
    "Dormand & Prince (1980)": "Dormand, J. R. and Prince, P. J. (1980). A family of embedded Runge-Kutta formulae. Journal of Computational and Applied Mathematics 6, 19-26.",
    "Enstad (1975)": "Enstad, G. G. (1975). On the theory of arching in mass flow hoppers. Chemical Engineering Science 30, 1273-1283.",
    "Haar & von Kármán (1909)": "Haar, A. and von Kármán, T. (1909). Zur Theorie der Spannungszustände in plastischen und sandartigen Medien. Nachrichten von der Gesellschaft der Wissenschaften zu Göttingen, Mathematisch-Physikalische Klasse, 204-218.",
    "Hairer et al. (1993)": "Hairer, E., Nørsett, S. P. and Wanner, G. (1993). Solving Ordinary Differential Equations I: Nonstiff Problems, 2nd edn. Springer, Berlin.",
    "Janssen (1895)": "Janssen, H. A. (1895). Versuche über Getreidedruck in Silozellen. Zeitschrift des Vereines deutscher Ingenieure 39, 1045-1049.",
    "Jenike (1961)": "Jenike, A. W. (1961). Gravity Flow of Bulk Solids. Bulletin 108, Utah Engineering Experiment Station, University of Utah, Salt Lake City.",
    "Jenike (1964)": "Jenike, A. W. (1964). Storage and Flow of Solids. Bulletin 123, Utah Engineering Experiment Station, University of Utah, Salt Lake City.",
    "Kramer (1996)": "Kramer, S. L. (1996). Geotechnical Earthquake Engineering. Prentice Hall, Upper Saddle River, NJ.",
    "Lancellotta (2002)": "Lancellotta, R. (2002). Analytical solution of passive earth pressure. Géotechnique 52(8), 617-619.",
    "Leung et al. (2019)": "Leung, L. Y. et al. (2019). [title not verified; full author list not verified]. Journal of Pharmaceutical Sciences 108, 464-475 (hopper design for pharmaceutical powders: the closed-form conical mass-flow limit, eqs. (5)-(6)).",
    "Look (2007)": "Look, B. (2007). Handbook of Geotechnical Investigation and Design Tables. Taylor & Francis, London (Table 19.13: passive earth pressure coefficients after Caquot & Kerisel (1948)).",
    "Mononobe & Matsuo (1929)": "Mononobe, N. and Matsuo, H. (1929). On the determination of earth pressures during earthquakes. Proceedings, World Engineering Congress, Tokyo, 9, 177-185 [volume and pages not verified].",
    "Müller-Breslau (1906)": "Müller-Breslau, H. (1906). Erddruck auf Stützmauern. Alfred Kröner, Stuttgart.",
    "Nedderman (1992)": "Nedderman, R. M. (1992). Statics and Kinematics of Granular Materials. Cambridge University Press, Cambridge.",
    "Okabe (1926)": "Okabe, S. (1926). General theory of earth pressure. Journal of the Japanese Society of Civil Engineers 12(1) [issue and pages not verified].",
    "Rankine (1857)": "Rankine, W. J. M. (1857). On the stability of loose earth. Philosophical Transactions of the Royal Society of London 147, 9-27.",
    "Reimbert & Reimbert (1976)": "Reimbert, M. and Reimbert, A. (1976). Silos: Theory and Practice. Trans Tech Publications, Clausthal.",
    "Rhodes (2008)": "Rhodes, M. (2008). Introduction to Particle Technology, 2nd edn. Wiley, Chichester.",
    "Rotter (2001)": "Rotter, J. M. (2001). Guide for the Economic Design of Circular Metal Silos. Spon Press, London.",
    "Rose & Tanaka (1956)": "Rose, H. E. and Tanaka, T. (1956). Rate of discharge of granular materials from bins and hoppers. The Engineer 202, 465-469.",
    "Savage (1965)": "Savage, S. B. (1965). The mass flow of granular materials derived from coupled velocity-stress fields. British Journal of Applied Physics 16, 1885-1888.",
    "Schulze (1994)": "Schulze, D. (1994). The prediction of initial stresses in hoppers. Bulk Solids Handling 14 [issue and pages not verified].",
    "Schulze (2008)": "Schulze, D. (2008). Powders and Bulk Solids: Behavior, Characterization, Storage and Flow. Springer, Berlin.",
    "Sokolovskii (1965)": "Sokolovskii, V. V. (1965). Statics of Granular Media. Pergamon Press, Oxford (translated from the Russian).",
    "Timoshenko & Woinowsky-Krieger (1959)": "Timoshenko, S. P. and Woinowsky-Krieger, S. (1959). Theory of Plates and Shells, 2nd edn. McGraw-Hill, New York.",
    "Walker (1966)": "Walker, D. M. (1966). An approximate theory for pressures and arching in hoppers. Chemical Engineering Science 21, 975-997.",
    "Walters (1973a)": "Walters, J. K. (1973a). A theoretical analysis of stresses in silos with vertical walls. Chemical Engineering Science 28, 13-21.",
    "Walters (1973b)": "Walters, J. K. (1973b). A theoretical analysis of stresses in axially-symmetric hoppers and bunkers. Chemical Engineering Science 28, 779-789.",
}

#: Other ways the same sources are written.
ALIASES: dict[str, str] = {
    "Beverloo, Leniger & van de Velde (1961)": "Beverloo et al. (1961)",
    "Haar and von Karman (1909)": "Haar & von Kármán (1909)",
    "Haar & von Karman (1909)": "Haar & von Kármán (1909)",
    "Mueller-Breslau (1906)": "Müller-Breslau (1906)",
    "Reimbert & Reimbert (1976)": "Reimbert & Reimbert (1976)",
    "Reimbert M. & A. (1976)": "Reimbert & Reimbert (1976)",
    "Rose and Tanaka (1956)": "Rose & Tanaka (1956)",
    "Hairer, Norsett & Wanner (1993)": "Hairer et al. (1993)",
    "CEN (2006)": "EN 1991-4:2006",
}

_AUTHOR = r"[A-Z][A-Za-zäöüÄÖÜß\-]+(?: (?:&|and) (?:van de |von )?[A-Z][A-Za-zäöüá\-]+| et al\.)?"
_CITATION = re.compile(
    rf"({_AUTHOR}(?:, [A-Z][A-Za-z\-]+ & [a-z ]*[A-Z][A-Za-z\-]+)?) \(((?:1[6-9]|20)\d\d[a-z]?)((?:, (?:1[6-9]|20)\d\d[a-z]?)*)\)"
)
_DOCS = re.compile(r"docs/([\w/.-]+\.md)(?:#([\w-]+))?")


def citations(text: str) -> list[str]:
    """The source keys a string cites ("Author (year)" and the code names EN 1991-4, ACI 313).

    A citation of several years of one author, "Jenike (1961, 1964)", gives one key per year;
    the letter that tells two papers of one year apart is part of the key, "Walters (1973a)".

    >>> citations("Nedderman (1992) eq. (5.4.23); Jenike (1961, 1964); EN 1991-4:2006, 4.2.3(3)")
    ['Nedderman (1992)', 'Jenike (1961)', 'Jenike (1964)', 'EN 1991-4:2006']
    >>> citations("Walters (1973a); Walters (1973b)")
    ['Walters (1973a)', 'Walters (1973b)']
    """
    keys: list[str] = []
    for m in _CITATION.finditer(text):
        author, first, more = m.group(1), m.group(2), m.group(3)
        for year in [first, *re.findall(r"\d{4}[a-z]?", more or "")]:
            key = f"{author} ({year})"
            keys.append(ALIASES.get(key, key))
    if re.search(r"\bEN 1991-4\b", text):
        keys.append("EN 1991-4:2006")
    if re.search(r"\bACI 313\b", text):
        keys.append("ACI 313")
    return list(dict.fromkeys(keys))


def docs_links(text: str) -> list[tuple[str, str | None]]:
    """The (page, anchor) pairs of every ``docs/<page>.md#<anchor>`` in a string (anchor None when absent).

    >>> docs_links("plane form: silocheck docs/theory/bunkers.md#plane-form-of-the-distribution-factor")
    [('theory/bunkers.md', 'plane-form-of-the-distribution-factor')]
    """
    return [(m.group(1), m.group(2)) for m in _DOCS.finditer(text)]


def unknown_sources(text: str) -> list[str]:
    """The cited keys that :data:`SOURCES` does not hold."""
    return [k for k in citations(text) if k not in SOURCES]


def heading_anchor(heading: str) -> str:
    """The anchor GitHub gives a Markdown heading (lower case, punctuation dropped, spaces to hyphens).

    >>> heading_anchor("Plane form of the distribution factor")
    'plane-form-of-the-distribution-factor'
    >>> heading_anchor("General wall and backfill: the numerical wedge")
    'general-wall-and-backfill-the-numerical-wedge'
    """
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")

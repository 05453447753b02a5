// MathJax 3 settings for the site: the \(...\) and \[...\] spans of pymdownx.arithmatex on the
// pages, and the $...$ of the notebooks' Markdown cells. The script itself is served from the
// site (assets/mathjax/tex-svg-full.js, copied from the django-static-mathjax package).
window.MathJax = {
  tex: {
    inlineMath: [["\\(", "\\)"], ["$", "$"]],
    displayMath: [["\\[", "\\]"], ["$$", "$$"]],
    processEscapes: true,
  },
  svg: { fontCache: "global" },
};

// The results browser's glue (occloop report): every <canvas data-chart="..."> becomes a Chart.js
// chart of the JSON configuration the page was written with. A dataset may carry `intervals`
// ([low, high] per value): they are drawn as whiskers on its bars or points.
(function () {
  "use strict";
  var palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                 "#7f7f7f", "#bcbd22", "#17becf"];
  var whiskers = {
    id: "occloopIntervals",
    afterDatasetsDraw: function (chart) {
      var ctx = chart.ctx;
      chart.data.datasets.forEach(function (dataset, i) {
        var meta = chart.getDatasetMeta(i);
        if (!dataset.intervals || meta.hidden) return;
        var scale = chart.scales[meta.yAxisID];
        ctx.save();
        ctx.strokeStyle = "#222";
        ctx.lineWidth = 1.2;
        meta.data.forEach(function (element, j) {
          var iv = dataset.intervals[j];
          if (!iv || iv[0] === null || iv[1] === null) return;
          var lo = scale.getPixelForValue(iv[0]), hi = scale.getPixelForValue(iv[1]), x = element.x;
          ctx.beginPath();
          ctx.moveTo(x, lo); ctx.lineTo(x, hi);
          ctx.moveTo(x - 4, lo); ctx.lineTo(x + 4, lo);
          ctx.moveTo(x - 4, hi); ctx.lineTo(x + 4, hi);
          ctx.stroke();
        });
        ctx.restore();
      });
    }
  };
  function draw(canvas) {
    var config = JSON.parse(canvas.getAttribute("data-chart"));
    config.data.datasets.forEach(function (dataset, i) {
      var colour = dataset.colour || palette[i % palette.length];
      if (!dataset.backgroundColor) dataset.backgroundColor = colour;
      if (!dataset.borderColor) dataset.borderColor = colour;
    });
    config.options = config.options || {};
    config.options.maintainAspectRatio = false;
    config.options.animation = false;
    config.plugins = [whiskers];
    new Chart(canvas, config);
  }
  document.addEventListener("DOMContentLoaded", function () {
    document.querySelectorAll("canvas[data-chart]").forEach(draw);
    document.body.setAttribute("data-charts-drawn", String(document.querySelectorAll("canvas[data-chart]").length));
  });
})();

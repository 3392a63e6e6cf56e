"""The results site: results/ rendered into mkdocs-material sources (see ``ipl.site.render``)."""

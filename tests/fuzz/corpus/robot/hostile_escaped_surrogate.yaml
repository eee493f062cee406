name: "\uD800"
id: "\udfff"
description: "\U00110000"
